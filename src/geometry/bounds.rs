use glam::DVec2;

/// Axis-aligned bounding box in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest x and y, m.
    pub min: DVec2,
    /// Largest x and y, m.
    pub max: DVec2,
}

impl Bounds {
    /// The box around `points`, or `None` for an empty iterator.
    pub fn around(points: impl IntoIterator<Item = DVec2>) -> Option<Bounds> {
        let mut iter = points.into_iter();
        let first = iter.next()?;
        let mut bounds = Bounds { min: first, max: first };
        for p in iter {
            bounds.min = bounds.min.min(p);
            bounds.max = bounds.max.max(p);
        }
        Some(bounds)
    }

    /// The smallest box holding both boxes.
    pub fn union(self, other: Bounds) -> Bounds {
        Bounds { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// Width (x extent) and height (y extent), m.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }

    /// Centre point, m.
    pub fn center(&self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    /// Whether `p` lies inside or on the box.
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}
