//! Per-knot rows of the quasi-static model and their derivatives (being written).
