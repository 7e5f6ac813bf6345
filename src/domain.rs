//! The box particle centres stay in, and the axes along which it repeats (periodic
//! boundaries, LIGGGHTS's `boundary p`).
//!
//! Along a periodic axis of length L a centre that leaves through one face comes back through
//! the other ([`Periodic::wrap`]), and two centres interact through the nearest of their images
//! ([`Periodic::image`]): the search structures, the narrow phase and the contact law all
//! measure separations that way. An axis must be at least three search cells long (see
//! [`crate::neighbour::by_name_in`]), so that each pair has one nearest image and a cell's
//! neighbours on either side are different cells.
//!
//! A separation shorter than L / 2 is left as it is, to the bit: a run with periodic axes whose
//! particles never come near a periodic face gives the bits of the same run without them.

use crate::{Real, Vec3};

/// The box particle centres must stay in, m, and its periodic axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
    /// Per axis (x, y, z), whether the box repeats along it.
    pub periodic: [bool; 3],
    /// Per axis, whether its lower face (`[0]`) and upper face (`[1]`) are outlets: a centre past
    /// an outlet leaves the run ([`crate::flow`]) instead of stopping it.
    pub outlets: [[bool; 2]; 3],
}

impl Domain {
    /// A box without periodic axes.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Domain {
            min,
            max,
            periodic: [false; 3],
            outlets: [[false; 2]; 3],
        }
    }

    /// The bounds a centre is held to: the box, unbounded past an outlet.
    fn bounds(&self) -> (Vec3, Vec3) {
        let (mut lo, mut hi) = (self.min, self.max);
        for k in 0..3 {
            if self.outlets[k][0] {
                lo[k] = Real::NEG_INFINITY;
            }
            if self.outlets[k][1] {
                hi[k] = Real::INFINITY;
            }
        }
        (lo, hi)
    }

    /// True when `x` lies inside (faces included), or past an outlet.
    pub fn contains(&self, x: &Vec3) -> bool {
        let (lo, hi) = self.bounds();
        (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
    }

    /// True when `x` lies past an outlet (then it leaves the run).
    pub fn discharges(&self, x: &Vec3) -> bool {
        (0..3).any(|k| {
            (self.outlets[k][0] && x[k] < self.min[k]) || (self.outlets[k][1] && x[k] > self.max[k])
        })
    }

    /// True when some face is an outlet.
    pub fn has_outlets(&self) -> bool {
        self.outlets.iter().flatten().any(|&o| o)
    }

    /// The periodic geometry of the box.
    pub fn periodic(&self) -> Periodic {
        Periodic {
            axes: self.periodic,
            min: self.min,
            length: self.max - self.min,
        }
    }

    /// True when every point of `x` lies inside: counted without a branch, so that the
    /// loop runs in vector lanes (NaN counts as outside).
    pub(crate) fn holds_all(&self, x: &[Vec3]) -> bool {
        let (lo, hi) = self.bounds();
        let outside = x.iter().fold(0u32, |n, x| {
            let inside = (x.x >= lo.x)
                & (x.x <= hi.x)
                & (x.y >= lo.y)
                & (x.y <= hi.y)
                & (x.z >= lo.z)
                & (x.z <= hi.z);
            n + u32::from(!inside)
        });
        outside == 0
    }
}

/// The periodic axes of a box, with its lower corner and lengths: what the search, the narrow
/// phase and the law need to measure a separation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodic {
    /// Per axis, whether it repeats.
    pub axes: [bool; 3],
    /// Lower corner of the box, m.
    pub min: Vec3,
    /// Period along each axis (the box's length), m.
    pub length: Vec3,
}

impl Periodic {
    /// No periodic axis.
    pub const NONE: Periodic = Periodic {
        axes: [false; 3],
        min: Vec3::new(0.0, 0.0, 0.0),
        length: Vec3::new(0.0, 0.0, 0.0),
    };

    /// True when some axis repeats.
    #[inline]
    pub fn any(&self) -> bool {
        self.axes.iter().any(|&a| a)
    }

    /// The nearest image of the separation `d`: along each periodic axis, `d - L round(d / L)`
    /// (unchanged, to the bit, when |d| < L / 2).
    #[inline]
    pub fn image(&self, mut d: Vec3) -> Vec3 {
        for k in 0..3 {
            if self.axes[k] {
                d[k] -= self.length[k] * (d[k] / self.length[k]).round();
            }
        }
        d
    }

    /// `x` brought back into [min, min + L) along each periodic axis (unchanged inside; a NaN
    /// stays NaN, for the state check to report).
    #[inline]
    pub fn wrap(&self, x: &mut Vec3) {
        for k in 0..3 {
            if self.axes[k] {
                let (lo, l) = (self.min[k], self.length[k]);
                let shifted = x[k] - l * ((x[k] - lo) / l).floor();
                // Rounding may leave x - L a hair below the lower face.
                x[k] = if shifted < lo { lo } else { shifted };
            }
        }
    }

    /// Every point of `x` wrapped.
    pub fn wrap_all(&self, x: &mut [Vec3]) {
        if self.any() {
            x.iter_mut().for_each(|x| self.wrap(x));
        }
    }
}

impl Default for Periodic {
    fn default() -> Self {
        Periodic::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xy() -> Periodic {
        Domain {
            min: Vec3::new(-1.0, 0.0, 0.0),
            max: Vec3::new(1.0, 3.0, 1.0),
            periodic: [true, true, false],
            outlets: [[false; 2]; 3],
        }
        .periodic()
    }

    #[test]
    fn the_image_is_the_nearest_and_short_separations_keep_their_bits() {
        let p = xy();
        let d = Vec3::new(0.3, -1.2, 5.0);
        assert_eq!(p.image(d), d, "short along x and y, z not periodic");
        let far = Vec3::new(1.9, 2.5, 0.0);
        let im = p.image(far);
        assert!((im - Vec3::new(-0.1, -0.5, 0.0)).norm() < 1e-15, "{im:?}");
        assert_eq!(Periodic::NONE.image(far), far);
    }

    #[test]
    fn wrapping_brings_a_centre_back_through_the_opposite_face() {
        let p = xy();
        let mut x = Vec3::new(1.25, -0.5, 7.0);
        p.wrap(&mut x);
        assert!((x - Vec3::new(-0.75, 2.5, 7.0)).norm() < 1e-15, "{x:?}");
        let mut inside = Vec3::new(0.999, 2.999, 0.5);
        p.wrap(&mut inside);
        assert_eq!(inside, Vec3::new(0.999, 2.999, 0.5));
        let mut on_face = Vec3::new(1.0, 3.0, 0.0);
        p.wrap(&mut on_face);
        assert_eq!((on_face.x, on_face.y), (-1.0, 0.0));
    }
}
