//! A scalar array on the padded grid (one ghost layer on each side), x fastest.

/// Values on a padded 3-D array of `dims = [n_x + 2, n_y + 2, n_z + 2]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Field {
    pub data: Vec<f64>,
    pub dims: [usize; 3],
}

impl Field {
    /// A zero field for `cells` interior cells per axis.
    pub fn zeros(cells: [usize; 3]) -> Self {
        let dims = [cells[0] + 2, cells[1] + 2, cells[2] + 2];
        Field {
            data: vec![0.0; dims[0] * dims[1] * dims[2]],
            dims,
        }
    }

    /// Linear index of padded `(i, j, k)`.
    #[inline(always)]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Index offset of one step along `axis`.
    #[inline(always)]
    pub fn stride(&self, axis: usize) -> usize {
        match axis {
            0 => 1,
            1 => self.dims[0],
            _ => self.dims[0] * self.dims[1],
        }
    }

    #[inline(always)]
    pub fn at(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[self.index(i, j, k)]
    }

    #[inline(always)]
    pub fn set(&mut self, i: usize, j: usize, k: usize, value: f64) {
        let n = self.index(i, j, k);
        self.data[n] = value;
    }

    pub fn fill(&mut self, value: f64) {
        self.data.iter_mut().for_each(|x| *x = value);
    }

    /// Bytes of storage.
    pub fn bytes(&self) -> usize {
        self.data.len() * std::mem::size_of::<f64>()
    }
}
