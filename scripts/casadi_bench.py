#!/usr/bin/env python3
"""Rust (Debian Ipopt 3.11.9) vs CasADi (bundled Ipopt 3.14) on the same TO and MPC NLPs.

Run through `scripts/bench-vs-casadi`, which makes the venv, builds the Rust side and exports the
scenario. This script

* reads the fully resolved scenario and our plan from `plan.json` (`tool-manip plan --out DIR`);
* builds the trajectory optimisation (5) (MODEL.md §2.4-2.8, §2.13) and the MPC (9) (§2.12) in
  CasADi, with the variable order, row order, bounds, boundary conditions and initial guess of
  `tool-manip/src/planner/trajectory_nlp.rs`, `initial_guess.rs` and `src/mpc/nlp.rs`;
* checks that CasADi's TO optimum is ours (J* to 1e-6 relative);
* interleaves, round by round: our TO bench, CasADi TO cold (default / tuned), our MPC bench,
  CasADi MPC warm sequence (default / tuned);
* prints one table with medians, p95, iterations and the ratios Rust / CasADi.

Rust benches are parsed from lines
    BENCH name=<id> median_ms=<x> p95_ms=<x> max_ms=<x> iterations_median=<x> n=<k>
(`to_cold` for the TO, `mpc_warm` for warm MPC steps, `mpc_cold` for the first step); for the TO,
the planner bench's line `planner default (adaptive, SCOTCH)  wall <x> ms  iters <k>` is the
fallback.

The MPC sequence mirrors benches/mpc.rs: P0 from the plan's start, one step per 0.5 s, x_t =
the previous step's first knot plus the bench's sensor noise (σ 1e-3 rad on θ_O and θ_G, 2e-3 rad
on θ_S, 1e-3 m on ŵ, ĥ; numpy's generator, so not the same draws), step 0 cold from the plan, the
others warm from the last solution shifted as in mpc/shift.rs.

Our option sets (PlannerOptions, MpcOptions, MpcSolverOptions defaults) are read from the Rust
sources at run time, with built-in copies as fallback; the header says which were used.

Only the solver call is timed (wall clock, `time.perf_counter`); CasADi's own `t_wall_total` is
reported beside it. g = 9.81 m/s² is the only model number written here: everything else comes
from the scenario in plan.json and from our option defaults.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass, field

import numpy as np

try:
    import casadi as ca
except ImportError:  # pragma: no cover - the wrapper installs it
    sys.exit("casadi is not installed: run scripts/bench-vs-casadi (it makes .venv-casadi)")

GRAVITY_MPS2 = 9.81  # tool-manip/src/params.rs
NV, NR = 9, 14  # variables and rows per knot (tool-manip/src/mechanics/mod.rs)
TH_O, TH_T, TH_G, F_AX, F_AY, F_T, F_N, U_X, U_Y = range(NV)
# MODEL.md §2.8 reference optimum of P0 (a check value, not a model number).
P0_J_STAR = 5050.518902099212
# δ at the goal in the deterministic guess (initial_guess.rs: GUESS_FINAL_DELTA_RAD).
GUESS_FINAL_DELTA_RAD = math.radians(165.0)
INF = math.inf

# Our option sets, mirrored from the Rust sources at run time (`read_rust_defaults`), falling back
# to these copies (PlannerOptions::default(), MpcOptions::default(), MpcSolverOptions::default()).
PLANNER_FALLBACK = {"tol": 1e-9, "max_iter": 3000, "mu_strategy": "adaptive",
                    "mumps_pivot_order": 3, "mumps_scaling": False,
                    "bound_mult_init_method": "mu-based", "min_refinement_steps": 0}
MPC_FALLBACK = {"horizon_knots": 160, "period_s": 0.5, "q_m": 100.0, "r": 0.01,
                "slack_weight": 1e3, "rate_factor": 2.0, "deadline_s": 0.4, "warm_start": True}
MPC_SOLVER_FALLBACK = {"tol": 1e-6, "max_iter": 200, "mu_strategy": "monotone",
                       "mumps_pivot_order": 3, "cold_mu_init": 0.1, "warm_mu_init": 1e-8,
                       "warm_bound_push": 1e-6, "warm_mult_bound_push": 1e-6,
                       "min_refinement_steps": 0}


def _rust_default_block(text: str, type_name: str) -> dict | None:
    """The `field: literal,` pairs of `impl Default for <type_name> { ... Self { ... } }`."""
    m = re.search(r"impl\s+Default\s+for\s+" + type_name + r"\s*\{(.*?)\n\}", text, re.S)
    if not m:
        return None
    out = {}
    for key, val in re.findall(r"^\s*(\w+):\s*(.+?),\s*$", m.group(1), re.M):
        val = val.strip()
        if d := re.fullmatch(r"Duration::from_millis\((\d+)\)", val):
            out[key + "_s"] = int(d.group(1)) / 1e3
        elif d := re.fullmatch(r"Duration::from_secs_f64\(([\d.eE+-]+)\)", val):
            out[key + "_s"] = float(d.group(1))
        elif val in ("true", "false"):
            out[key] = val == "true"
        elif re.fullmatch(r'"[^"]*"', val):
            out[key] = val[1:-1]
        elif re.fullmatch(r"[+-]?\d+", val.replace("_", "")):
            out[key] = int(val.replace("_", ""))
        elif re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", val.replace("_", "")):
            out[key] = float(val.replace("_", ""))
    return out


def read_rust_defaults(repo: str) -> tuple[dict, dict, dict, list[str]]:
    """PlannerOptions, MpcOptions and MpcSolverOptions defaults from our sources; every key the
    sources lack (or cannot be parsed) keeps its fallback. Returns the sets and where each came
    from."""
    sets = []
    for rel, type_name, fallback in (
        ("tool-manip/src/planner/solver_options.rs", "PlannerOptions", PLANNER_FALLBACK),
        ("tool-manip/src/mpc/options.rs", "MpcOptions", MPC_FALLBACK),
        ("tool-manip/src/mpc/options.rs", "MpcSolverOptions", MPC_SOLVER_FALLBACK),
    ):
        merged, origin = dict(fallback), f"{type_name}: built-in copy"
        try:
            parsed = _rust_default_block(open(os.path.join(repo, rel), encoding="utf-8").read(),
                                         type_name)
        except OSError:
            parsed = None
        if parsed:
            found = [k for k in fallback if k in parsed]
            merged.update({k: parsed[k] for k in found})
            missing = [k for k in fallback if k not in parsed]
            origin = f"{type_name}: {rel}" + (f" (built-in for {', '.join(missing)})"
                                              if missing else "")
        sets.append((merged, origin))
    (planner, o1), (mpc, o2), (mpc_solver, o3) = sets
    return planner, mpc, mpc_solver, [o1, o2, o3]


def ipopt_option_sets(planner: dict, mpc: dict, mpc_solver: dict) -> dict:
    """CasADi/Ipopt option dictionaries.

    "default" = Ipopt's defaults except the tolerance and iteration limit, which are ours so that
    both sides stop at the same accuracy; "tuned" = our option sets as our code applies them
    (PlannerOptions::apply; MpcSolverOptions::apply + apply_regime; warm_start_init_point yes on
    warm solves as ipopt::SolveControl::warm_start sets it; the deadline as max_wall_time)."""
    scaling = bool(planner["mumps_scaling"])
    to_tuned = {
        "tol": planner["tol"], "max_iter": planner["max_iter"],
        "mu_strategy": planner["mu_strategy"], "mumps_pivot_order": planner["mumps_pivot_order"],
        "mumps_scaling": 77 if scaling else 0, "mumps_permuting_scaling": 7 if scaling else 0,
        "bound_mult_init_method": planner["bound_mult_init_method"],
        "min_refinement_steps": planner["min_refinement_steps"],
    }
    ms = mpc_solver
    common = {
        "tol": ms["tol"], "max_iter": ms["max_iter"], "mu_strategy": ms["mu_strategy"],
        "mumps_pivot_order": ms["mumps_pivot_order"], "mumps_permuting_scaling": 0,
        "mumps_scaling": 0,
        "warm_start_bound_push": ms["warm_bound_push"],
        "warm_start_bound_frac": ms["warm_bound_push"],
        "warm_start_slack_bound_push": ms["warm_bound_push"],
        "warm_start_slack_bound_frac": ms["warm_bound_push"],
        "warm_start_mult_bound_push": ms["warm_mult_bound_push"],
        "min_refinement_steps": ms["min_refinement_steps"],
        "max_wall_time": mpc["deadline_s"],
    }
    return {
        "to_default": {"tol": planner["tol"], "max_iter": planner["max_iter"]},
        "to_tuned": to_tuned,
        "mpc_default": {"tol": ms["tol"], "max_iter": ms["max_iter"]},
        "mpc_tuned_cold": {**common, "mu_init": ms["cold_mu_init"]},
        "mpc_tuned_warm": {**common, "mu_init": ms["warm_mu_init"], "warm_start_init_point": "yes"},
    }


# --------------------------------------------------------------------------------------------
# Scenario


@dataclass
class Scenario:
    w: float
    h: float
    m_o: float
    com: tuple[float, float]
    rho: float
    m_t: float
    s: tuple[float, float]
    t: tuple[float, float]
    gamma: float
    mu_b: float
    mu_a: float
    theta_s: float
    u_max: float
    moment_max: float
    knots: int  # N intervals
    goal: float
    start_theta_t: float
    rate_o: float
    rate_t: float
    q_o: float
    r: float
    knot_period: float
    f_max: float
    f_n_min: float
    kappa: float
    theta_o_margin: float

    @staticmethod
    def from_json(d: dict) -> "Scenario":
        o, tl, fl, g, tk, b = (d[k] for k in ("object", "tool", "floor", "grasp", "task", "bounds"))
        return Scenario(
            w=o["width_m"], h=o["height_m"], m_o=o["mass_kg"], com=tuple(o["com_m"]),
            rho=o["vertex_rho"], m_t=tl["mass_kg"], s=tuple(tl["grasp_m"]),
            t=tuple(tl["com_m"]), gamma=tl["gamma_rad"], mu_b=tl["mu"], mu_a=fl["mu"],
            theta_s=g["theta_s_rad"], u_max=g["u_max_n"], moment_max=g["moment_max_nm"],
            knots=int(tk["knots"]), goal=tk["goal_theta_o_rad"],
            start_theta_t=tk["start_theta_t_rad"], rate_o=tk["rate_theta_o_rad"],
            rate_t=tk["rate_theta_t_rad"], q_o=tk["q_o"], r=tk["r"],
            knot_period=tk["knot_period_s"], f_max=b["f_max_n"], f_n_min=b["f_n_min_n"],
            kappa=b["kappa_rad"], theta_o_margin=b["theta_o_margin_rad"],
        )


# --------------------------------------------------------------------------------------------
# Per-knot model (MODEL.md §2.5-2.6, mechanics/knot.rs row order)


def knot_rows(z, sc: Scenario, w, h, com, theta_s):
    """E1-E7, I1-I6, G1 of one knot. w, h, com, theta_s may be numbers or SX (MPC parameters)."""
    th_o, th_t, th_g, f_ax, f_ay, f_t, f_n, u_x, u_y = (z[i] for i in range(NV))
    c_o, s_o = ca.cos(th_o), ca.sin(th_o)
    c_t, s_t = ca.cos(th_t), ca.sin(th_t)
    c_g, s_g = ca.cos(th_g), ca.sin(th_g)
    delta = th_t - th_o
    arm_a = w * ca.sin(delta) - h * ca.cos(delta)
    arm_b = w * ca.cos(delta) + h * ca.sin(delta)
    eps = delta - 3.0 * math.pi / 4.0
    fv_x = ca.cos(eps) * f_t - ca.sin(eps) * f_n
    fv_y = ca.sin(eps) * f_t + ca.cos(eps) * f_n
    fb_x = c_t * f_t - s_t * f_n
    fb_y = s_t * f_t + c_t * f_n
    fg_x = c_g * u_x - s_g * u_y
    fg_y = s_g * u_x + c_g * u_y
    wo, wt = sc.m_o * GRAVITY_MPS2, sc.m_t * GRAVITY_MPS2
    (s_x, s_y), (t_x, t_y) = sc.s, sc.t
    v_x, v_y = t_x - s_x, t_y - s_y
    cx, cy = com
    rho = sc.rho
    return [
        f_ax + fb_x,                                                   # E1
        f_ay + fb_y - wo,                                              # E2
        f_t * arm_a + f_n * arm_b - wo * (cx * c_o - cy * s_o),        # E3
        fg_x - fb_x,                                                   # E4
        fg_y - fb_y - wt,                                              # E5
        s_x * f_n - s_y * f_t - wt * (c_t * v_x - s_t * v_y),          # E6
        th_t - th_g - theta_s - sc.gamma,                              # E7
        f_ax - sc.mu_a * f_ay,                                         # I1
        -f_ax - sc.mu_a * f_ay,                                        # I2
        f_t - sc.mu_b * f_n,                                           # I3
        -f_t - sc.mu_b * f_n,                                          # I4
        fv_x - rho * fv_y,                                             # I5
        -fv_x - rho * fv_y,                                            # I6
        th_t - th_o,                                                   # G1
    ]


def knot_row_bounds(sc: Scenario):
    lo = [0.0] * NR
    up = [0.0] * NR
    lo[5], up[5] = -sc.moment_max, sc.moment_max  # E6 ranged (§2.13)
    for i in range(7, 13):
        lo[i] = -INF
    lo[13], up[13] = math.pi / 2 + sc.kappa, math.pi - sc.kappa
    return lo, up


def knot_var_bounds(sc: Scenario):
    fm, um = sc.f_max, sc.u_max
    lo = [-sc.theta_o_margin, -INF, -INF, -fm, 0.0, -fm, sc.f_n_min, -um, -um]
    up = [sc.goal + sc.theta_o_margin, INF, INF, fm, fm, fm, fm, um, um]
    return lo, up


# --------------------------------------------------------------------------------------------
# TO (trajectory_nlp.rs)


@dataclass
class ToProblem:
    nlp: dict
    x0: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    nnz_jac: int
    nnz_hess: int


def build_to(sc: Scenario) -> ToProblem:
    K = sc.knots + 1
    x = ca.SX.sym("x", NV * K)
    z = [x[NV * k: NV * (k + 1)] for k in range(K)]
    g = []
    for k in range(K):
        g += knot_rows(z[k], sc, sc.w, sc.h, sc.com, sc.theta_s)
    for k in range(K - 1):
        g += [z[k + 1][TH_O] - z[k][TH_O], z[k + 1][TH_T] - z[k][TH_T]]
    f = 0
    for k in range(K):
        if k > 0:
            f += sc.q_o * (z[k][TH_O] - sc.goal) ** 2
        f += sc.r * (z[k][U_X] ** 2 + z[k][U_Y] ** 2)
    g = ca.vertcat(*g)

    vlo, vup = knot_var_bounds(sc)
    lbx = np.tile(vlo, K)
    ubx = np.tile(vup, K)
    last = NV * (K - 1)
    for i, v in ((TH_O, 0.0), (TH_T, sc.start_theta_t), (last + TH_O, sc.goal)):
        lbx[i] = ubx[i] = v
    rlo, rup = knot_row_bounds(sc)
    lbg = np.concatenate([np.tile(rlo, K), np.tile([-sc.rate_o, -sc.rate_t], K - 1)])
    ubg = np.concatenate([np.tile(rup, K), np.tile([sc.rate_o, sc.rate_t], K - 1)])

    jac = ca.jacobian(g, x).sparsity()
    lam = ca.SX.sym("lam", g.shape[0])
    hess = ca.tril(ca.hessian(f + ca.dot(lam, g), x)[0]).sparsity()
    return ToProblem(
        nlp={"x": x, "f": f, "g": g},
        x0=initial_guess(sc),
        lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg,
        nnz_jac=jac.nnz(),
        nnz_hess=hess.nnz(),
    )


def initial_guess(sc: Scenario) -> np.ndarray:
    """initial_guess.rs: θ_O ramps at its rate bound, δ swings from δ_0 to 165°."""
    x = np.zeros(NV * (sc.knots + 1))
    delta_0 = sc.start_theta_t  # θ_O,0 = 0
    for k in range(sc.knots + 1):
        th_o = min(sc.goal, k * sc.rate_o)
        progress = th_o / sc.goal
        th_t = th_o + delta_0 + progress * (GUESS_FINAL_DELTA_RAD - delta_0)
        zk = x[NV * k: NV * (k + 1)]
        zk[TH_O], zk[TH_T] = th_o, th_t
        zk[TH_G] = th_t - sc.theta_s - sc.gamma
        zk[F_AY] = sc.m_o * GRAVITY_MPS2
        zk[F_N] = 1.0
        zk[U_Y] = 1.0
    return x


def to_objective_parts(sc: Scenario, x: np.ndarray):
    zz = x.reshape(-1, NV)
    tracking = float(np.sum(sc.q_o * (zz[1:, TH_O] - sc.goal) ** 2))
    force = float(np.sum(sc.r * (zz[:, U_X] ** 2 + zz[:, U_Y] ** 2)))
    return tracking, force


# --------------------------------------------------------------------------------------------
# MPC (mpc/nlp.rs, mpc/parameters.rs, mpc/options.rs)


@dataclass
class MpcSettings:
    """MpcOptions::default()."""

    horizon: int = 160
    period_s: float = 0.5
    q_m: float = 100.0
    r: float = 0.01
    slack_weight: float = 1e3
    rate_factor: float = 2.0


@dataclass
class MpcProblem:
    nlp: dict
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    rate: tuple[float, float]
    n: int
    nnz_jac: int


SLACKS = 4  # σ_O⁺, σ_O⁻, σ_T⁺, σ_T⁻


def mpc_rate_bounds(sc: Scenario, ms: MpcSettings):
    per = lambda rate: rate / sc.knot_period * ms.rate_factor * ms.period_s  # noqa: E731
    return per(sc.rate_o), per(sc.rate_t)


def build_mpc(sc: Scenario, ms: MpcSettings) -> MpcProblem:
    """Variables z_{t+1}..z_{t+N} then 4 slacks; rows 14 per knot then 2 rate rows per interval,
    the first elastic around the measured x_t. Parameters p = [θ_O,t, θ_T,t, θ_S, ŵ, ĥ, θ̄_O...]."""
    n = ms.horizon
    x = ca.SX.sym("x", NV * n + SLACKS)
    p = ca.SX.sym("p", 5 + n)
    th_o_t, th_t_t, theta_s, w_hat, h_hat = (p[i] for i in range(5))
    ref = p[5:]
    # The COM keeps its place relative to the size (MpcNlp::step_params).
    com = (sc.com[0] * w_hat / sc.w, sc.com[1] * h_hat / sc.h)
    z = [x[NV * k: NV * (k + 1)] for k in range(n)]
    sig = x[NV * n:]
    g = []
    for k in range(n):
        g += knot_rows(z[k], sc, w_hat, h_hat, com, theta_s)
    g += [z[0][TH_O] + sig[0] - sig[1] - th_o_t, z[0][TH_T] + sig[2] - sig[3] - th_t_t]
    for k in range(1, n):
        g += [z[k][TH_O] - z[k - 1][TH_O], z[k][TH_T] - z[k - 1][TH_T]]
    f = 0
    for k in range(n):
        f += ms.q_m * (z[k][TH_O] - ref[k]) ** 2 + ms.r * (z[k][U_X] ** 2 + z[k][U_Y] ** 2)
    f += ms.slack_weight * ca.sum1(sig)
    g = ca.vertcat(*g)

    vlo, vup = knot_var_bounds(sc)
    lbx = np.concatenate([np.tile(vlo, n), np.zeros(SLACKS)])
    ubx = np.concatenate([np.tile(vup, n), np.full(SLACKS, INF)])
    rlo, rup = knot_row_bounds(sc)
    d_o, d_t = mpc_rate_bounds(sc, ms)
    lbg = np.concatenate([np.tile(rlo, n), np.tile([-d_o, -d_t], n)])
    ubg = np.concatenate([np.tile(rup, n), np.tile([d_o, d_t], n)])
    return MpcProblem(
        nlp={"x": x, "p": p, "f": f, "g": g},
        lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, rate=(d_o, d_t), n=n,
        nnz_jac=ca.jacobian(g, x).sparsity().nnz(),
    )


class HorizonReference:
    """simulation/reference.rs + mpc/parameters.rs: the plan linearly interpolated in time,
    clamped at its ends, θ_O padded with the goal after the end."""

    def __init__(self, knots: np.ndarray, knot_period: float, goal: float, period_s: float):
        self.knots, self.dt_plan, self.goal, self.period = knots, knot_period, goal, period_s
        self.duration = knot_period * (len(knots) - 1)

    def at(self, time_s: float) -> np.ndarray:
        last = len(self.knots) - 1
        s = min(max(time_s / self.dt_plan, 0.0), float(last))
        k = min(int(math.floor(s)), max(last - 1, 0))
        wgt = min(max(s - k, 0.0), 1.0)
        a, b = self.knots[k], self.knots[min(k + 1, last)]
        return a + wgt * (b - a)

    def knot_at(self, time_s: float) -> np.ndarray:
        t = time_s if math.isfinite(time_s) else 0.0
        z = self.at(max(t, 0.0)).copy()
        if t > self.duration:
            z[TH_O] = self.goal
        return z

    def theta_o(self, time_s: float, n: int) -> np.ndarray:
        return np.array([self.knot_at(time_s + (k + 1) * self.period)[TH_O] for k in range(n)])

    def initial_knots(self, time_s: float, n: int, grasp_offset: float) -> np.ndarray:
        x = np.zeros(NV * n)
        for k in range(n):
            zk = self.knot_at(time_s + (k + 1) * self.period)
            zk[TH_G] = zk[TH_T] - grasp_offset
            x[NV * k: NV * (k + 1)] = zk
        return x


def minimal_slacks(x: np.ndarray, n: int, meas: tuple[float, float], rate: tuple[float, float]):
    """MpcNlp::set_minimal_slacks: the least σ that satisfy the first rate rows."""
    for which, var in enumerate((TH_O, TH_T)):
        lo, up = meas[which] - rate[which], meas[which] + rate[which]
        v = x[var]
        x[NV * n + 2 * which] = max(lo - v, 0.0)
        x[NV * n + 2 * which + 1] = max(v - up, 0.0)


def shift_blocks(v: np.ndarray, block: int, shift: int) -> np.ndarray:
    """shift.rs `shift_blocks`: dst[j] = src[min(j + shift, count − 1)] per block."""
    b = v.reshape(-1, block)
    idx = np.minimum(np.arange(len(b)) + shift, len(b) - 1)
    return b[idx].ravel()


def shift_solution(x, lam_x, lam_g, n, shift, slack_weight):
    """shift.rs `shift_primal_dual` in CasADi's sign convention: x, λ (knot rows per knot, rate
    rows per interval) and the knots' bound multipliers shifted by `shift` knots, last repeated;
    slacks zeroed (the caller sets the minimal ones); the slacks' z_L rebuilt from the first
    rate rows' shifted λ so that ρ_σ ± λ − z_L = 0. CasADi's lam_x is z_U − z_L."""
    kv, kr = NV * n, NR * n
    x1 = np.concatenate([shift_blocks(x[:kv], NV, shift), np.zeros(SLACKS)])
    lg1 = np.concatenate([shift_blocks(lam_g[:kr], NR, shift),
                          shift_blocks(lam_g[kr:], 2, shift)])
    lam_o, lam_t = lg1[kr], lg1[kr + 1]
    z_l_slack = np.maximum([slack_weight + lam_o, slack_weight - lam_o,
                            slack_weight + lam_t, slack_weight - lam_t], 0.0)
    lx1 = np.concatenate([shift_blocks(lam_x[:kv], NV, shift), -z_l_slack])
    return x1, lx1, lg1


# --------------------------------------------------------------------------------------------
# Solving and timing


def make_solver(name: str, nlp: dict, ipopt_opts: dict):
    opts = {
        "print_time": False,
        "record_time": True,
        # CasADi post-processing that our Rust code does not do (λ of the parameters).
        "calc_lam_p": False,
        # Ipopt 3.14 changed this default to "no"; 3.11 (ours) projects the final x onto the
        # original bounds. Without it, the MPC slacks come back at -9e-9 instead of 0, which
        # shifts the MPC objective by ρ_σ·Σσ ≈ -4e-5. It only touches the returned point.
        "ipopt": {"print_level": 0, "sb": "yes", "honor_original_bounds": "yes", **ipopt_opts},
    }
    return ca.nlpsol(name, "ipopt", nlp, opts)


@dataclass
class SolveRecord:
    wall_ms: float
    casadi_wall_ms: float
    iterations: int
    status: str
    success: bool
    objective: float
    x: np.ndarray = field(repr=False)
    lam_x: np.ndarray = field(repr=False)
    lam_g: np.ndarray = field(repr=False)


def timed_solve(solver, **kw) -> SolveRecord:
    t0 = time.perf_counter()
    sol = solver(**kw)
    wall = (time.perf_counter() - t0) * 1e3
    st = solver.stats()
    return SolveRecord(
        wall_ms=wall,
        casadi_wall_ms=1e3 * float(st.get("t_wall_total", float("nan"))),
        iterations=int(st.get("iter_count", -1)),
        status=str(st.get("return_status", "?")),
        success=bool(st.get("success", False)),
        objective=float(sol["f"]),
        x=np.array(sol["x"]).ravel(),
        lam_x=np.array(sol["lam_x"]).ravel(),
        lam_g=np.array(sol["lam_g"]).ravel(),
    )


def pct(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    # Nearest rank, like a bench that sorts and indexes.
    i = min(len(v) - 1, max(0, math.ceil(q / 100.0 * len(v)) - 1))
    return v[i]


def med(values):
    return statistics.median(values) if values else float("nan")


@dataclass
class Series:
    """One row of the table: per-solve wall times (ms) and iterations."""

    label: str
    wall: list = field(default_factory=list)
    casadi_wall: list = field(default_factory=list)
    iters: list = field(default_factory=list)
    failures: int = 0
    objectives: list = field(default_factory=list)
    note: str = ""
    # Rust rows come pre-aggregated from the bench output (one record per round).
    agg: dict | None = None
    rounds: list = field(default_factory=list)

    def median(self):
        return self.agg["median_ms"] if self.agg else med(self.wall)

    def p95(self):
        return self.agg.get("p95_ms", float("nan")) if self.agg else pct(self.wall, 95)

    def iters_median(self):
        return self.agg.get("iterations_median", float("nan")) if self.agg else med(self.iters)

    def n(self):
        return int(self.agg.get("n", 0)) if self.agg else len(self.wall)


def run_casadi_to(prob: ToProblem, solvers: dict, repeats: int, series: dict, checks: list):
    """`repeats` cold solves per option set, the sets alternating solve by solve."""
    last = {}
    for _ in range(repeats):
        for label, solver in solvers.items():
            s = series.setdefault(label, Series(label))
            rec = timed_solve(solver, x0=prob.x0, lbx=prob.lbx, ubx=prob.ubx,
                              lbg=prob.lbg, ubg=prob.ubg)
            s.wall.append(rec.wall_ms)
            s.casadi_wall.append(rec.casadi_wall_ms)
            s.iters.append(rec.iterations)
            s.objectives.append(rec.objective)
            s.failures += 0 if rec.success else 1
            last[label] = rec
    checks.extend(last.items())


@dataclass
class Noise:
    """benches/mpc.rs: sensor-sized noise on each measurement (σ in rad and m)."""

    theta_o: float = 1e-3
    theta_g: float = 1e-3
    theta_s: float = 2e-3
    size: float = 1e-3


def run_casadi_mpc(sc, ms, prob: MpcProblem, ref: HorizonReference, cold_solver, warm_solver,
                   steps: int, measurement: str, noise: Noise | None, label: str, series: dict):
    """One MPC sequence as in benches/mpc.rs: `steps` steps at t = k·Δt from the plan's start,
    the first cold (plan knots), the others warm from the last accepted solution shifted by the
    knots elapsed. x_t is the previous step's first knot ("predicted", as our bench: a plant that
    lands where the MPC said) or the plan at t ("plan"), plus the bench's noise."""
    n = prob.n
    cold = series.setdefault(label + ", cold step 0", Series(label + ", cold step 0"))
    warm = series.setdefault(label + ", warm steps", Series(label + ", warm steps"))
    rng = np.random.default_rng(7)
    gauss = (lambda sd: float(rng.normal(0.0, sd)) if sd > 0 else 0.0) if noise else (lambda sd: 0.0)
    nz = noise or Noise(0.0, 0.0, 0.0, 0.0)
    z = ref.knot_at(0.0)
    last = None  # (SolveRecord, time) of the last accepted solution
    for j in range(steps):
        time_s = j * ms.period_s
        if measurement == "plan":
            z = ref.knot_at(time_s)
        theta_o = z[TH_O] + gauss(nz.theta_o)
        theta_g = z[TH_G] + gauss(nz.theta_g)
        theta_s = sc.theta_s + gauss(nz.theta_s)
        size = (sc.w + gauss(nz.size), sc.h + gauss(nz.size))
        # MpcMeasurement::from_sensors: θ_T = θ_G^enc + θ_S^tac + γ_T.
        meas = (theta_o, theta_g + theta_s + sc.gamma)
        p = np.concatenate([[meas[0], meas[1], theta_s, size[0], size[1]],
                            ref.theta_o(time_s, n)])
        bounds = dict(lbx=prob.lbx, ubx=prob.ubx, lbg=prob.lbg, ubg=prob.ubg, p=p)
        shift = None
        if last is not None:
            shift = int(min(max(round((time_s - last[1]) / ms.period_s), 0), n))
            if shift >= n:
                shift = None
        if shift is None:
            x0 = np.concatenate([ref.initial_knots(time_s, n, theta_s + sc.gamma),
                                 np.zeros(SLACKS)])
            minimal_slacks(x0, n, meas, prob.rate)
            rec = timed_solve(cold_solver, x0=x0, **bounds)
            target = cold
        else:
            prev = last[0]
            x0, lx0, lg0 = shift_solution(prev.x, prev.lam_x, prev.lam_g, n, shift,
                                          ms.slack_weight)
            minimal_slacks(x0, n, meas, prob.rate)
            rec = timed_solve(warm_solver, x0=x0, lam_x0=lx0, lam_g0=lg0, **bounds)
            target = warm
        target.wall.append(rec.wall_ms)
        target.casadi_wall.append(rec.casadi_wall_ms)
        target.iters.append(rec.iterations)
        target.objectives.append(rec.objective)
        if rec.success and np.all(np.isfinite(rec.x)):
            last = (rec, time_s)
            z = rec.x[:NV].copy()
        else:
            target.failures += 1
            if last is not None:  # fallback: the previous solution shifted
                k = min(int(round((time_s - last[1]) / ms.period_s)), n - 1)
                z = last[0].x[NV * k: NV * (k + 1)].copy()


# --------------------------------------------------------------------------------------------
# Rust benches

BENCH_RE = re.compile(r"^BENCH\s+(.*)$")
KV_RE = re.compile(r"(\w+)=(\S+)")
PLANNER_RE = re.compile(
    r"^planner default \(adaptive, SCOTCH\)\s+wall\s+([\d.]+)\s+ms\s+iters\s+(\d+)")


def parse_bench_lines(text: str) -> dict:
    out = {}
    for line in text.splitlines():
        m = BENCH_RE.match(line.strip())
        if not m:
            continue
        kv = dict(KV_RE.findall(m.group(1)))
        name = kv.pop("name", None)
        if not name:
            continue
        rec = {}
        for k, v in kv.items():
            try:
                rec[k] = float(v)
            except ValueError:
                rec[k] = v
        out[name] = rec
    return out


MPC_LINE_RE = re.compile(
    r"^(cold|warm)\s+×\s*(\d+)\s+solve ms median\s+([\d.]+)\s+p95\s+([\d.]+)\s+max\s+([\d.]+)"
    r"\s+\|\s+iters median\s+([\d.]+)")


def parse_mpc_report(text: str) -> dict:
    """Fallback for benches/mpc.rs without BENCH lines: its first block, titled "default (...)"
    (MpcOptions::default()), has `  cold ×1 solve ms median x p95 x max x | iters median k ...`
    and the same for warm."""
    out, inside, blocks = {}, False, 0
    for line in text.splitlines():
        if line.strip() and not line.startswith(" "):
            blocks += line.startswith("default") and not out
            inside = line.startswith("default") and not out and blocks == 1
            continue
        m = MPC_LINE_RE.match(line.strip())
        if inside and m:
            kind, n, medv, p95, mx, it = m.groups()
            out[f"mpc_{kind}"] = {"median_ms": float(medv), "p95_ms": float(p95),
                                  "max_ms": float(mx), "iterations_median": float(it),
                                  "n": float(n)}
    return out


# The planner bench's first variant, the nearest to Ipopt's defaults (monotone μ, AMD ordering;
# MUMPS scaling off, unlike Ipopt's default).
PLANNER_BASE_RE = re.compile(
    r"^monotone, AMD, no MUMPS scaling\s+wall\s+([\d.]+)\s+ms\s+iters\s+(\d+)")


def parse_planner(text: str, pattern=PLANNER_RE):
    for line in text.splitlines():
        m = pattern.match(line.strip())
        if m:
            return {"median_ms": float(m.group(1)), "iterations_median": float(m.group(2))}
    return None


def run_command(cmd: list, cwd: str, log: list) -> tuple[int, str]:
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True)
    except OSError as e:
        log.append(f"$ {shlex.join(cmd)}  (could not run: {e})")
        return 127, ""
    log.append(f"$ {shlex.join(cmd)}  ({time.perf_counter() - t0:.1f} s, exit {proc.returncode})")
    return proc.returncode, proc.stdout


def merge_agg(series: Series, rec: dict):
    """Several rounds of one Rust bench: keep every round's numbers, report their median."""
    series.rounds.append(rec)
    keys = set().union(*[r.keys() for r in series.rounds])
    agg = {}
    for k in keys:
        vals = [r[k] for r in series.rounds if isinstance(r.get(k), float)]
        if vals:
            agg[k] = sum(vals) if k == "n" else med(vals)
    series.agg = agg


def load_plan_knots(plan: dict, json_path: str) -> np.ndarray:
    """Our plan's knots: a list in plan.json (older CLI), else plan.csv beside it."""
    knots = plan.get("knots")
    if isinstance(knots, list):
        return np.array(knots, dtype=float)
    csv_path = os.path.join(os.path.dirname(os.path.abspath(json_path)), "plan.csv")
    with open(csv_path, encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
        cols = [header.index(c) for c in ("theta_o_rad", "theta_t_rad", "theta_g_rad", "f_ax_n",
                                          "f_ay_n", "f_t_n", "f_n_n", "u_x_n", "u_y_n")]
        rows = [[float(v) for v in line.strip().split(",")] for line in fh if line.strip()]
    out = np.array(rows)[:, cols]
    if isinstance(knots, int) and knots != len(out):
        sys.exit(f"{csv_path}: {len(out)} knots, plan.json says {knots}")
    return out


# --------------------------------------------------------------------------------------------
# Report


def fmt(v, spec=".1f"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def ratio(a, b):
    if a is None or b is None or not b or math.isnan(a) or math.isnan(b):
        return float("nan")
    return a / b


def versions():
    info = {"casadi": ca.__version__, "python": platform.python_version(), "numpy": np.__version__}
    libdir = os.path.dirname(ca.__file__)
    ipopt = [f for f in os.listdir(libdir) if re.match(r"libipopt\.so\.\d+\.\d+\.\d+$", f)]
    info["ipopt (CasADi)"] = ipopt[0].split(".so.")[1] if ipopt else "?"
    for hdr, key in (("include/coin-or/IpoptConfig.h", "IPOPT_VERSION"),
                     ("include/coin-or/mumps/dmumps_c.h", "MUMPS_VERSION"),
                     ("include/dmumps_c.h", "MUMPS_VERSION")):
        path = os.path.join(libdir, hdr)
        if os.path.exists(path):
            m = re.search(rf'#define {key} "([^"]+)"', open(path, encoding="utf-8").read())
            if m:
                name = "ipopt (CasADi)" if key == "IPOPT_VERSION" else "mumps (CasADi)"
                info[name] = m.group(1)
    return info


def casadi_has_scotch() -> bool:
    """The wheel's MUMPS links METIS only; with ICNTL(7) = 3 MUMPS then falls back."""
    libdir = os.path.dirname(ca.__file__)
    for f in os.listdir(libdir):
        if f.startswith("libcoinmumps.so"):
            try:
                data = open(os.path.join(libdir, f), "rb").read()
            except OSError:
                return False
            return b"SCOTCH_graphOrder" in data or b"esmumps" in data
    return False


def print_table(rows, title):
    print(f"\n{title}")
    hdr = (f"{'solve':<44} {'n':>4} {'median ms':>10} {'p95 ms':>9} {'iters':>6} "
           f"{'casadi t_wall ms':>16} {'fail':>4}")
    print(hdr)
    print("-" * len(hdr))
    for s in rows:
        if s is None:
            continue
        if s.agg is None and not s.wall:
            print(f"{s.label:<44} {s.note}")
            continue
        cw = med(s.casadi_wall) if s.casadi_wall else float("nan")
        print(f"{s.label:<44} {s.n():>4} {fmt(s.median()):>10} {fmt(s.p95()):>9} "
              f"{fmt(s.iters_median(), '.0f'):>6} {fmt(cw):>16} {s.failures:>4}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plan-json", required=True, help="plan.json from `tool-manip plan --out DIR`")
    ap.add_argument("--repo", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--repeats", type=int, default=5, help="cold TO solves per variant and round")
    ap.add_argument("--rounds", type=int, default=1, help="interleaved Rust/CasADi rounds")
    ap.add_argument("--mpc-steps", type=int, default=60,
                    help="MPC steps per sequence, the first cold (our bench's STEPS, default 60)")
    ap.add_argument("--no-noise", action="store_true",
                    help="MPC measurements without the bench's sensor noise")
    ap.add_argument("--measurement", choices=("predicted", "plan"), default="predicted",
                    help="MPC x_t: the previous solution's first knot (nominal closed loop) "
                         "or the plan at t")
    ap.add_argument("--horizon", type=int, default=0,
                    help="MPC horizon (default: MpcOptions::default() from our sources)")
    ap.add_argument("--rust-to-cmd", default="cargo bench -p tool-manip --bench planner -- {repeats}")
    ap.add_argument("--rust-mpc-cmd", default="cargo bench -p tool-manip --bench mpc -- {steps}")
    ap.add_argument("--no-rust", action="store_true", help="CasADi side only")
    ap.add_argument("--no-mpc", action="store_true")
    ap.add_argument("--log", help="write the Rust bench outputs here")
    args = ap.parse_args()

    plan = json.load(open(args.plan_json, encoding="utf-8"))
    sc = Scenario.from_json(plan["scenario"])
    plan_knots = load_plan_knots(plan, args.plan_json)
    planner_o, mpc_o, mpc_solver_o, origins = read_rust_defaults(args.repo)
    ipopt_sets = ipopt_option_sets(planner_o, mpc_o, mpc_solver_o)
    ms = MpcSettings(horizon=args.horizon or mpc_o["horizon_knots"], period_s=mpc_o["period_s"],
                     q_m=mpc_o["q_m"], r=mpc_o["r"], slack_weight=mpc_o["slack_weight"],
                     rate_factor=mpc_o["rate_factor"])
    cores = os.cpu_count()
    ver = versions()
    print(f"bench-vs-casadi: {cores} cores ({platform.processor() or platform.machine()}), "
          + ", ".join(f"{k} {v}" for k, v in ver.items()))
    print("load average at start: " + " ".join(f"{v:.2f}" for v in os.getloadavg()))
    print(f"scenario from {args.plan_json}: N = {sc.knots}, goal {sc.goal:.6f} rad; "
          f"our plan J = {plan['objective']!r} in {plan['iterations']} iterations")
    print("our options mirrored from " + "; ".join(origins))
    for name, opts in ipopt_sets.items():
        print(f"  ipopt {name:<15} " + " ".join(f"{k}={v}" for k, v in opts.items()))

    t0 = time.perf_counter()
    to = build_to(sc)
    to_solvers = {
        "CasADi TO cold, default": make_solver("to_default", to.nlp, ipopt_sets["to_default"]),
        "CasADi TO cold, tuned": make_solver("to_tuned", to.nlp, ipopt_sets["to_tuned"]),
    }
    print(f"CasADi TO: {to.nlp['x'].shape[0]} variables, {to.nlp['g'].shape[0]} rows, "
          f"Jacobian nnz {to.nnz_jac}, Hessian nnz (lower) {to.nnz_hess}; "
          f"built in {time.perf_counter() - t0:.2f} s")
    if not args.no_mpc:
        t0 = time.perf_counter()
        mpc = build_mpc(sc, ms)
        ref = HorizonReference(plan_knots, sc.knot_period, sc.goal, ms.period_s)
        mpc_solvers = {
            "CasADi MPC default":
                (make_solver("mpc_default", mpc.nlp, ipopt_sets["mpc_default"]),) * 2,
            "CasADi MPC tuned":
                (make_solver("mpc_tuned_cold", mpc.nlp, ipopt_sets["mpc_tuned_cold"]),
                 make_solver("mpc_tuned_warm", mpc.nlp, ipopt_sets["mpc_tuned_warm"])),
        }
        print(f"CasADi MPC: {mpc.nlp['x'].shape[0]} variables, {mpc.nlp['g'].shape[0]} rows, "
              f"{mpc.nlp['p'].shape[0]} parameters, Jacobian nnz {mpc.nnz_jac}; rate bounds "
              f"{mpc.rate[0]:.4g}/{mpc.rate[1]:.4g} rad per {ms.period_s} s; built in "
              f"{time.perf_counter() - t0:.2f} s")

    series: dict[str, Series] = {}
    rust_to = Series("Rust TO cold (PlannerOptions::default)")
    rust_to_base = Series("Rust TO cold, monotone + AMD (~Ipopt dflt)")
    rust_mpc = Series("Rust MPC default, warm steps")
    rust_mpc_cold = Series("Rust MPC default, cold step 0")
    log: list[str] = []
    checks: list = []
    mpc_available = None
    for _ in range(args.rounds):
        if not args.no_rust:
            cmd = shlex.split(args.rust_to_cmd.format(repeats=args.repeats))
            rc, out = run_command(cmd, args.repo, log)
            log.append(out)
            bench = parse_bench_lines(out)
            rec = bench.get("to_cold") or parse_planner(out)
            if rec:
                if "n" not in rec:
                    rec["n"] = float(args.repeats)
                merge_agg(rust_to, rec)
            else:
                rust_to.note = f"no timing line in the planner bench output (exit {rc})"
            base = bench.get("to_cold_monotone_amd") or parse_planner(out, PLANNER_BASE_RE)
            if base:
                base.setdefault("n", float(args.repeats))
                merge_agg(rust_to_base, base)
        run_casadi_to(to, to_solvers, args.repeats, series, checks)
        if args.no_mpc:
            continue
        if not args.no_rust and mpc_available is not False:
            cmd = shlex.split(args.rust_mpc_cmd.format(steps=args.mpc_steps,
                                                       repeats=args.repeats))
            rc, out = run_command(cmd, args.repo, log)
            log.append(out)
            bench = parse_bench_lines(out)
            if "mpc_warm" not in bench:
                bench.update(parse_mpc_report(out))
            warm = bench.get("mpc_warm")
            if rc == 0 and warm:
                mpc_available = True
                merge_agg(rust_mpc, warm)
                if "mpc_cold" in bench:
                    merge_agg(rust_mpc_cold, bench["mpc_cold"])
            else:
                mpc_available = False
                rust_mpc.note = "rust MPC bench not available"
                tail = out.strip().splitlines()[-3:]
                log.append("(no BENCH name=mpc_warm line; last lines: " + " | ".join(tail) + ")")
        for label, (cold_s, warm_s) in mpc_solvers.items():
            run_casadi_mpc(sc, ms, mpc, ref, cold_s, warm_s, args.mpc_steps, args.measurement,
                           None if args.no_noise else Noise(), label, series)

    # ---- objective check
    print("\nTO objective check (CasADi vs ours):")
    ours = float(plan["objective"])
    all_ok = True
    for label, rec in checks[-len(to_solvers):]:
        tr, fo = to_objective_parts(sc, rec.x)
        rel_plan = abs(rec.objective - ours) / abs(ours)
        rel_ref = abs(rec.objective - P0_J_STAR) / P0_J_STAR
        p0 = abs(ours - P0_J_STAR) / P0_J_STAR < 1e-6
        ok = rec.success and rel_plan < 1e-6 and (rel_ref < 1e-6 if p0 else True)
        all_ok &= ok
        ref_txt = (f"vs MODEL.md J* {P0_J_STAR!r}: rel {rel_ref:.1e}" if p0
                   else "MODEL.md J* n/a (not P0)")
        print(f"  {label:<26} {rec.status:<16} J = {rec.objective!r} (tracking {tr:.9f}, force "
              f"{fo:.9f}); vs our plan: rel {rel_plan:.1e}; {ref_txt} -> "
              f"{'OK' if ok else 'MISMATCH'}")
        print(f"  {'':<26} max |x_casadi - x_ours| = "
              f"{np.max(np.abs(rec.x - plan_knots.ravel())):.2e} (plan.csv has 13 digits)")

    # ---- table
    to_rows = [rust_to, rust_to_base if rust_to_base.agg else None,
               series.get("CasADi TO cold, default"), series.get("CasADi TO cold, tuned")]
    print_table(to_rows, f"TO (5), N = {sc.knots}, cold solves "
                         f"({args.repeats} per round, {args.rounds} round(s))")
    if not args.no_mpc:
        if args.no_rust:
            rust_mpc.note = "rust MPC bench not run (--no-rust)"
        mpc_rows = [rust_mpc, rust_mpc_cold if rust_mpc_cold.agg else None,
                    series.get("CasADi MPC default, warm steps"),
                    series.get("CasADi MPC default, cold step 0"),
                    series.get("CasADi MPC tuned, warm steps"),
                    series.get("CasADi MPC tuned, cold step 0")]
        print_table(mpc_rows, f"MPC (9), horizon {ms.horizon}, {args.mpc_steps} steps per "
                              f"sequence (1 cold, then warm), x_t = {args.measurement}"
                              f"{'' if args.no_noise else ' + sensor noise'}")

    print("\nratios (Rust / CasADi, < 1 means Rust is faster):")
    pairs = [("TO cold median", rust_to, "CasADi TO cold, default", "CasADi TO cold, tuned",
              "median")]
    if not args.no_mpc:
        pairs += [("MPC warm median", rust_mpc, "CasADi MPC default, warm steps",
                   "CasADi MPC tuned, warm steps", "median"),
                  ("MPC warm p95", rust_mpc, "CasADi MPC default, warm steps",
                   "CasADi MPC tuned, warm steps", "p95")]
        if rust_mpc_cold.agg:
            pairs.append(("MPC cold step 0", rust_mpc_cold, "CasADi MPC default, cold step 0",
                          "CasADi MPC tuned, cold step 0", "median"))
    for name, rs, d, t, stat in pairs:
        if rs.agg is None:
            print(f"  {name:<16} {rs.note or 'rust bench not run'}")
            continue
        rv = getattr(rs, stat)()
        dv, tv = getattr(series[d], stat)(), getattr(series[t], stat)()
        print(f"  {name:<16} Rust/CasADi-default {fmt(ratio(rv, dv), '.2f')}   "
              f"Rust/CasADi-tuned {fmt(ratio(rv, tv), '.2f')}   "
              f"(iterations {fmt(rs.iters_median(), '.0f')} vs "
              f"{fmt(series[d].iters_median(), '.0f')} / {fmt(series[t].iters_median(), '.0f')})")

    if rust_to_base.agg:
        d = series["CasADi TO cold, default"]
        print(f"  {'TO like options':<16} Rust monotone+AMD / CasADi-default "
              f"{fmt(ratio(rust_to_base.median(), d.median()), '.2f')}   (iterations "
              f"{fmt(rust_to_base.iters_median(), '.0f')} vs {fmt(d.iters_median(), '.0f')}: "
              f"the same algorithm, so mostly the linear solver)")
    print("\nload average at end: " + " ".join(f"{v:.2f}" for v in os.getloadavg())
          + f" (on {cores} cores; absolute times move with load, ratios less so)")
    print("\nnotes:")
    print("  default = Ipopt defaults with our tol/max_iter (MPC: x0 shifted, multipliers passed "
          "but unused without warm_start_init_point); tuned = our option sets as listed above.")
    if not casadi_has_scotch():
        print("  CasADi's MUMPS has no SCOTCH: mumps_pivot_order 3 is accepted but MUMPS falls "
              "back to its automatic ordering choice.")
    print("  CasADi calls OptimizeTNLP on every solve (MUMPS analysis repeated); our MPC "
          "re-optimises (analysis kept).")
    if args.log:
        with open(args.log, "w", encoding="utf-8") as fh:
            fh.write("\n".join(log) + "\n")
        print(f"  Rust bench output: {args.log}")
    else:
        for line in log:
            if line.startswith("$ "):
                print("  " + line)
    if not all_ok:
        print("\nTO objective check FAILED: CasADi's optimum is not ours", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
