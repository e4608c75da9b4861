//! Reader of the shim's KKT dumps (`TM_KKT_DUMP=DIR`, see the shim): one
//! matrix as MUMPS received it, MUMPS's verdict, and the first right-hand
//! side solved with it and MUMPS's solution.

/// One dumped KKT system.
#[derive(Clone, Debug)]
pub struct KktDump {
    pub n: usize,
    pub rows: Vec<i32>,
    pub cols: Vec<i32>,
    pub values: Vec<f64>,
    /// MUMPS's INFO(1) after the factorisation.
    pub mumps_info: i32,
    /// MUMPS's INFOG(12): negative pivots (the inertia Ipopt used).
    pub mumps_negative: usize,
    pub rhs: Option<Vec<f64>>,
    pub mumps_solution: Option<Vec<f64>>,
}

impl KktDump {
    /// Parses the text format; the error names the line.
    pub fn parse(text: &str) -> Result<KktDump, String> {
        let mut lines = text.lines().enumerate();
        let (_, header) = lines.next().ok_or("empty dump")?;
        let head: Vec<i64> = header
            .split_whitespace()
            .map(|t| t.parse::<i64>().map_err(|e| format!("line 1: {e}")))
            .collect::<Result<_, _>>()?;
        if head.len() != 4 || head[0] <= 0 || head[1] < 0 || head[3] < 0 {
            return Err(format!(
                "line 1: expected `n nz info1 negevals`, got `{header}`"
            ));
        }
        let (n, nz) = (head[0] as usize, head[1] as usize);
        let mut dump = KktDump {
            n,
            rows: Vec::with_capacity(nz),
            cols: Vec::with_capacity(nz),
            values: Vec::with_capacity(nz),
            mumps_info: head[2] as i32,
            mumps_negative: head[3] as usize,
            rhs: None,
            mumps_solution: None,
        };
        for _ in 0..nz {
            let (no, line) = lines.next().ok_or("truncated triplets")?;
            let mut t = line.split_whitespace();
            let mut field = || t.next().ok_or(format!("line {}: short triplet", no + 1));
            let r = field()?
                .parse::<i32>()
                .map_err(|e| format!("line {}: {e}", no + 1))?;
            let c = field()?
                .parse::<i32>()
                .map_err(|e| format!("line {}: {e}", no + 1))?;
            let v = field()?
                .parse::<f64>()
                .map_err(|e| format!("line {}: {e}", no + 1))?;
            dump.rows.push(r);
            dump.cols.push(c);
            dump.values.push(v);
        }
        while let Some((no, label)) = lines.next() {
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                let (no, line) = lines.next().ok_or(format!("truncated `{label}`"))?;
                v.push(
                    line.trim()
                        .parse::<f64>()
                        .map_err(|e| format!("line {}: {e}", no + 1))?,
                );
            }
            match label.trim() {
                "rhs" => dump.rhs = Some(v),
                "sol" => dump.mumps_solution = Some(v),
                other => return Err(format!("line {}: unknown section `{other}`", no + 1)),
            }
        }
        Ok(dump)
    }

    /// y = A x for the symmetric matrix (triangle triplets, duplicates summed).
    pub fn multiply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for ((&r, &c), &v) in self.rows.iter().zip(&self.cols).zip(&self.values) {
            let (i, j) = (r as usize - 1, c as usize - 1);
            y[i] += v * x[j];
            if i != j {
                y[j] += v * x[i];
            }
        }
        y
    }

    /// ‖b − A x‖∞ / (‖A‖∞ ‖x‖∞ + ‖b‖∞).
    pub fn backward_error(&self, x: &[f64], b: &[f64]) -> f64 {
        let ax = self.multiply(x);
        let r = ax
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let mut row = vec![0.0f64; self.n];
        for ((&r, &c), &v) in self.rows.iter().zip(&self.cols).zip(&self.values) {
            let (i, j) = (r as usize - 1, c as usize - 1);
            row[i] += v.abs();
            if i != j {
                row[j] += v.abs();
            }
        }
        let norm = row.iter().fold(0.0f64, |m, v| m.max(*v));
        let xn = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let bn = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        r / (norm * xn + bn).max(f64::MIN_POSITIVE)
    }
}
