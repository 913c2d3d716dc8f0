use crate::spatial::Vec3;

/// A force and a moment about a stated point, both in ground axes (N, N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force, N.
    pub force: Vec3,
    /// Moment about the reference point, N·m.
    pub moment: Vec3,
}

impl Wrench {
    /// The force `force` applied at `point` (plus a pure couple `torque`), as a wrench about `about`:
    /// moment `(point − about) × force + torque`.
    pub fn of_force(force: Vec3, point: &Vec3, torque: Vec3, about: &Vec3) -> Self {
        Wrench {
            force,
            moment: (point - about).cross(&force) + torque,
        }
    }

    /// The six components `[Fx, Fy, Fz, Mx, My, Mz]`.
    pub fn components(&self) -> [f64; 6] {
        [
            self.force.x,
            self.force.y,
            self.force.z,
            self.moment.x,
            self.moment.y,
            self.moment.z,
        ]
    }

    /// From `[Fx, Fy, Fz, Mx, My, Mz]`.
    pub fn from_components(c: &[f64; 6]) -> Self {
        Wrench {
            force: Vec3::new(c[0], c[1], c[2]),
            moment: Vec3::new(c[3], c[4], c[5]),
        }
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

impl std::ops::Mul<f64> for Wrench {
    type Output = Wrench;
    fn mul(self, k: f64) -> Wrench {
        Wrench {
            force: self.force * k,
            moment: self.moment * k,
        }
    }
}

impl std::ops::Neg for Wrench {
    type Output = Wrench;
    fn neg(self) -> Wrench {
        Wrench {
            force: -self.force,
            moment: -self.moment,
        }
    }
}
