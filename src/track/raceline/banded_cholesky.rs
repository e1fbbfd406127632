//! Cholesky factorisation of symmetric positive definite *cyclic banded* matrices.
//!
//! A cyclic banded matrix of size `n` and half-bandwidth `p` has `M[i][j] ≠ 0` only where the
//! cyclic distance between `i` and `j` is at most `p`, so besides the band it has two corner
//! triangles (the wrap-around couplings of a closed loop). In the lower factor `L` the rows
//! `0..n−p` keep exactly the band (the corners only touch the last `p` rows), while the last `p`
//! rows fill in completely. Storing the band plus those dense rows takes O(p·n) memory, and
//! factorising and solving take O(p²·n) and O(p·n) time: no dense n×n work anywhere.

/// Why a matrix could not be factorised.
#[derive(Clone, Debug, PartialEq)]
pub enum FactorError {
    /// The matrix is too small for its bandwidth: the band would wrap onto itself.
    TooSmall {
        /// Matrix size.
        n: usize,
        /// Half-bandwidth.
        half_bandwidth: usize,
    },
    /// The diagonals do not all have length `n`.
    BadShape {
        /// Expected length.
        n: usize,
        /// Which diagonal (0 = main) has the wrong length.
        diagonal: usize,
        /// Its length.
        len: usize,
    },
    /// A pivot was not positive and finite: the matrix is not (numerically) positive definite.
    NotPositiveDefinite {
        /// Row of the failing pivot.
        row: usize,
        /// The pivot value before the square root.
        pivot: f64,
    },
}

/// `L` with `L·Lᵀ = M` for an SPD cyclic banded `M`.
#[derive(Clone, Debug)]
pub struct CyclicBandCholesky {
    n: usize,
    p: usize,
    /// Rows `0..n−p`: `band[i·(p+1) + k] = L[i][i−k]` for `k = 0..=p` (zero where `i < k`).
    band: Vec<f64>,
    /// Rows `n−p..n`: the full row `L[i][0..=i]` (entries right of the diagonal are zero).
    tail: Vec<Vec<f64>>,
}

impl CyclicBandCholesky {
    /// Factorises the SPD matrix given by its upper cyclic diagonals: `diagonals[k][i]` is
    /// `M[i][(i + k) mod n]` for `k = 0..=p` (so `diagonals[0]` is the main diagonal) and the
    /// lower half follows by symmetry. Needs `n > 2p` so every entry is named once.
    pub fn new(diagonals: &[Vec<f64>]) -> Result<CyclicBandCholesky, FactorError> {
        let p = diagonals.len().saturating_sub(1);
        let n = diagonals.first().map_or(0, Vec::len);
        if n <= 2 * p || n == 0 {
            return Err(FactorError::TooSmall { n, half_bandwidth: p });
        }
        if let Some((k, d)) = diagonals.iter().enumerate().find(|(_, d)| d.len() != n) {
            return Err(FactorError::BadShape { n, diagonal: k, len: d.len() });
        }
        let mut f =
            CyclicBandCholesky { n, p, band: vec![0.0; (n - p) * (p + 1)], tail: vec![vec![0.0; n]; p] };
        for i in 0..n {
            for j in f.first_col(i)..=i {
                f.fill_entry(diagonals, i, j)?;
            }
        }
        Ok(f)
    }

    /// Solves `M x = b` in place (`b` becomes `x`). `b` must have the matrix size.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        debug_assert_eq!(b.len(), self.n);
        // Forward: L y = b, row by row.
        for i in 0..self.n {
            let start = self.first_col(i);
            let known: f64 = b[start..i].iter().enumerate().map(|(k, y)| self.get(i, start + k) * y).sum();
            b[i] = (b[i] - known) / self.get(i, i);
        }
        // Backward: Lᵀ x = y, column by column, so only stored entries of L are read.
        for i in (0..self.n).rev() {
            b[i] /= self.get(i, i);
            let (start, xi) = (self.first_col(i), b[i]);
            for (k, y) in b[start..i].iter_mut().enumerate() {
                *y -= self.get(i, start + k) * xi;
            }
        }
    }

    /// Computes `L[i][j]` from `M[i][j]` and the already known entries to its left.
    fn fill_entry(&mut self, diagonals: &[Vec<f64>], i: usize, j: usize) -> Result<(), FactorError> {
        // Only columns stored in both rows contribute: from the later of their first columns.
        let start = self.first_col(i).max(self.first_col(j));
        let mut sum = matrix_entry(diagonals, self.n, i, j);
        for k in start..j {
            sum -= self.get(i, k) * self.get(j, k);
        }
        let value = if i == j {
            if !(sum > 0.0 && sum.is_finite()) {
                return Err(FactorError::NotPositiveDefinite { row: i, pivot: sum });
            }
            sum.sqrt()
        } else {
            sum / self.get(j, j)
        };
        self.set(i, j, value);
        Ok(())
    }

    /// First column holding a stored entry of row `i` of `L`.
    fn first_col(&self, i: usize) -> usize {
        if i >= self.n - self.p { 0 } else { i.saturating_sub(self.p) }
    }

    /// `L[i][j]` for `first_col(i) ≤ j ≤ i`.
    fn get(&self, i: usize, j: usize) -> f64 {
        if i >= self.n - self.p {
            self.tail[i + self.p - self.n][j]
        } else {
            self.band[i * (self.p + 1) + (i - j)]
        }
    }

    fn set(&mut self, i: usize, j: usize, value: f64) {
        if i >= self.n - self.p {
            self.tail[i + self.p - self.n][j] = value;
        } else {
            self.band[i * (self.p + 1) + (i - j)] = value;
        }
    }
}

/// `M[i][j]` for `j ≤ i` from the upper cyclic diagonals: inside the band it is
/// `diagonals[i−j][j]`, in the corner (cyclic distance `n − (i−j)`) it is `diagonals[n−i+j][i]`.
fn matrix_entry(diagonals: &[Vec<f64>], n: usize, i: usize, j: usize) -> f64 {
    let p = diagonals.len() - 1;
    let d = i - j;
    if d <= p {
        diagonals[d][j]
    } else if n - d <= p {
        diagonals[n - d][i]
    } else {
        0.0
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // the dense reference code reads best with indices
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A deterministic "random" number in (−1, 1) from an index (no RNG crate).
    fn noise(k: usize) -> f64 {
        libm::sin(12.9898 * k as f64 + 78.233) * 0.999
    }

    /// Dense `BᵀB + I` where `B` is cyclic banded with half-bandwidth 1, so the product has
    /// half-bandwidth 2 including the corners.
    fn dense_spd(n: usize) -> Vec<Vec<f64>> {
        let mut b = vec![vec![0.0; n]; n];
        for (i, row) in b.iter_mut().enumerate() {
            row[(i + n - 1) % n] = noise(3 * i);
            row[i] = 2.0 + noise(3 * i + 1);
            row[(i + 1) % n] = noise(3 * i + 2);
        }
        let mut m = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                m[i][j] = (0..n).map(|k| b[k][i] * b[k][j]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
            }
        }
        m
    }

    fn diagonals_of(m: &[Vec<f64>], p: usize) -> Vec<Vec<f64>> {
        let n = m.len();
        (0..=p).map(|k| (0..n).map(|i| m[i][(i + k) % n]).collect()).collect()
    }

    /// Gaussian elimination with partial pivoting, the independent reference.
    fn dense_solve(m: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
        let n = b.len();
        let mut a: Vec<Vec<f64>> =
            m.iter().zip(b).map(|(row, &bi)| [row.clone(), vec![bi]].concat()).collect();
        for c in 0..n {
            let piv = (c..n).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs())).unwrap();
            a.swap(c, piv);
            for r in c + 1..n {
                let f = a[r][c] / a[c][c];
                for k in c..=n {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
        let mut x = vec![0.0; n];
        for r in (0..n).rev() {
            let tail: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
            x[r] = (a[r][n] - tail) / a[r][r];
        }
        x
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn matches_a_dense_solve_on_cyclic_pentadiagonal_matrices() {
        for n in [5, 6, 7, 11, 40] {
            let m = dense_spd(n);
            // The generator must really give a cyclic pentadiagonal matrix with corners.
            assert!(m[0][n - 1].abs() > 1e-3 && m[0][n - 2].abs() > 1e-3 || n < 6);
            let rhs: Vec<f64> = (0..n).map(|i| noise(1000 + i) * 10.0).collect();
            let expected = dense_solve(&m, &rhs);
            let factor = CyclicBandCholesky::new(&diagonals_of(&m, 2)).unwrap();
            let mut x = rhs.clone();
            factor.solve_in_place(&mut x);
            for i in 0..n {
                assert!((x[i] - expected[i]).abs() < 1e-11, "n {n} row {i}: {} vs {}", x[i], expected[i]);
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn factor_reproduces_the_matrix() {
        let n = 9;
        let m = dense_spd(n);
        let f = CyclicBandCholesky::new(&diagonals_of(&m, 2)).unwrap();
        let l = |i: usize, j: usize| if j >= f.first_col(i) && j <= i { f.get(i, j) } else { 0.0 };
        for i in 0..n {
            for j in 0..n {
                let llt: f64 = (0..n).map(|k| l(i, k) * l(j, k)).sum();
                assert!((llt - m[i][j]).abs() < 1e-12, "({i},{j}): {llt} vs {}", m[i][j]);
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn rejects_indefinite_and_misshapen_input() {
        let n = 8;
        let diagonals = vec![vec![1.0; n], vec![2.0; n], vec![0.0; n]];
        assert!(matches!(CyclicBandCholesky::new(&diagonals), Err(FactorError::NotPositiveDefinite { .. })));
        let short = vec![vec![1.0; 4], vec![0.0; 4], vec![0.0; 4]];
        assert_eq!(
            CyclicBandCholesky::new(&short).unwrap_err(),
            FactorError::TooSmall { n: 4, half_bandwidth: 2 }
        );
        let ragged = vec![vec![1.0; n], vec![0.0; n - 1]];
        assert!(matches!(CyclicBandCholesky::new(&ragged), Err(FactorError::BadShape { diagonal: 1, .. })));
    }
}
