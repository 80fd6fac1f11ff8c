//! Tridiagonal solvers (Thomas algorithm, and its cyclic form by
//! Sherman-Morrison), working in caller-provided scratch space.

/// Solves a_i x_{i-1} + b_i x_i + c_i x_{i+1} = d_i in place (d becomes x).
/// `scratch` has at least d.len() elements. The systems here are
/// diagonally dominant, so no pivoting is needed.
pub fn solve(a: &[f64], b: &[f64], c: &[f64], d: &mut [f64], scratch: &mut [f64]) {
    let n = d.len();
    let cp = &mut scratch[..n];
    let mut beta = b[0];
    d[0] /= beta;
    for i in 1..n {
        cp[i - 1] = c[i - 1] / beta;
        beta = b[i] - a[i] * cp[i - 1];
        d[i] = (d[i] - a[i] * d[i - 1]) / beta;
    }
    for i in (0..n.saturating_sub(1)).rev() {
        d[i] -= cp[i] * d[i + 1];
    }
}

/// Cyclic system: as `solve`, plus a_0 couples x_{n-1} and c_{n-1} couples x_0.
/// Needs n >= 3; `b` is modified, `u` and `scratch` have n elements each.
pub fn solve_cyclic(a: &[f64], b: &mut [f64], c: &[f64], d: &mut [f64], u: &mut [f64], scratch: &mut [f64]) {
    let n = d.len();
    let (alpha, beta) = (c[n - 1], a[0]);
    let gamma = -b[0];
    b[0] -= gamma;
    b[n - 1] -= alpha * beta / gamma;
    solve(a, b, c, d, scratch);
    u.iter_mut().for_each(|x| *x = 0.0);
    u[0] = gamma;
    u[n - 1] = alpha;
    solve(a, b, c, u, scratch);
    let fact = (d[0] + beta * d[n - 1] / gamma) / (1.0 + u[0] + beta * u[n - 1] / gamma);
    for i in 0..n {
        d[i] -= fact * u[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclic_matches_dense_residual() {
        let n = 7;
        let a: Vec<f64> = (0..n).map(|i| -1.0 - 0.1 * i as f64).collect();
        let c: Vec<f64> = (0..n).map(|i| -0.5 - 0.05 * i as f64).collect();
        let b0: Vec<f64> = (0..n).map(|i| 4.0 + i as f64).collect();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let (mut b, mut x, mut u, mut s) = (b0.clone(), rhs.clone(), vec![0.0; n], vec![0.0; n]);
        solve_cyclic(&a, &mut b, &c, &mut x, &mut u, &mut s);
        for i in 0..n {
            let r = a[i] * x[(i + n - 1) % n] + b0[i] * x[i] + c[i] * x[(i + 1) % n] - rhs[i];
            assert!(r.abs() < 1e-12, "row {i}: {r}");
        }
    }
}
