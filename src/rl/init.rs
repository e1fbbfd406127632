//! Weight initialisation from the project's seeded RNG (candle's own RNG cannot be seeded).
//! libm keeps the draws bit-identical natively and on wasm.

use crate::rng::Rng;

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u1 = 1.0 - rng.next_f64(); // (0, 1]: ln stays finite
    let u2 = rng.next_f64();
    libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
}

/// A `rows × cols` row-major matrix with orthonormal rows or columns (whichever are fewer),
/// scaled by `gain` (Saxe et al. 2014, as in the PPO reference implementations).
pub(crate) fn orthogonal(rng: &mut Rng, rows: usize, cols: usize, gain: f64) -> Vec<f32> {
    let (n, m) = (rows.max(cols), rows.min(cols));
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(m);
    while basis.len() < m {
        let mut v: Vec<f64> = (0..n).map(|_| normal(rng)).collect();
        // Modified Gram–Schmidt, twice for numerical orthogonality.
        for _ in 0..2 {
            for q in &basis {
                let d: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
            }
        }
        let norm = libm::sqrt(v.iter().map(|a| a * a).sum::<f64>());
        if norm > 1e-6 {
            basis.push(v.into_iter().map(|a| a / norm).collect());
        }
    }
    let mut w = vec![0.0f32; rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            let x = if rows >= cols { basis[c][r] } else { basis[r][c] };
            w[r * cols + c] = (gain * x) as f32;
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthogonal_columns_and_rows() {
        let mut rng = Rng::new(3);
        for (rows, cols) in [(8, 3), (3, 8), (5, 5)] {
            let w = orthogonal(&mut rng, rows, cols, 1.0);
            // W Wᵀ (rows ≤ cols) or Wᵀ W (rows ≥ cols) is the identity.
            let k = rows.min(cols);
            for i in 0..k {
                for j in 0..k {
                    let d: f64 = if rows >= cols {
                        (0..rows).map(|r| w[r * cols + i] as f64 * w[r * cols + j] as f64).sum()
                    } else {
                        (0..cols).map(|c| w[i * cols + c] as f64 * w[j * cols + c] as f64).sum()
                    };
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((d - want).abs() < 1e-5, "{rows}x{cols} [{i},{j}] = {d}");
                }
            }
        }
    }
}
