//! Grain columns (structure of arrays). Rotation columns exist only when some contact can
//! exert a torque (tangential friction or rolling resistance on).

use super::vec3::V3;

#[derive(Debug, Clone, Default)]
pub struct Grains {
    pub pos: Vec<V3>,
    pub vel: Vec<V3>,
    pub force: Vec<V3>,
    pub radius: Vec<f64>,
    pub mass: Vec<f64>,
    pub inv_mass: Vec<f64>,
    /// Angular velocity ω [rad/s]; empty when rotation is off.
    pub omega: Vec<V3>,
    /// Torque [N m]; empty when rotation is off.
    pub torque: Vec<V3>,
    /// 1 / I, I = 0.4 m R² (solid sphere); empty when rotation is off.
    pub inv_inertia: Vec<f64>,
}

impl Grains {
    /// Grains at rest at `pos` with radii `radius` and density `rho` [kg/m³].
    pub fn new(pos: Vec<V3>, radius: Vec<f64>, rho: f64, rotation: bool) -> Self {
        let n = pos.len();
        let mass: Vec<f64> = radius
            .iter()
            .map(|r| rho * 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .collect();
        let inv_mass = mass.iter().map(|m| 1.0 / m).collect();
        let (omega, torque, inv_inertia) = if rotation {
            let ii = mass
                .iter()
                .zip(&radius)
                .map(|(m, r)| 1.0 / (0.4 * m * r * r))
                .collect();
            (vec![[0.0; 3]; n], vec![[0.0; 3]; n], ii)
        } else {
            (Vec::new(), Vec::new(), Vec::new())
        };
        Self {
            pos,
            vel: vec![[0.0; 3]; n],
            force: vec![[0.0; 3]; n],
            radius,
            mass,
            inv_mass,
            omega,
            torque,
            inv_inertia,
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn rotation(&self) -> bool {
        !self.omega.is_empty()
    }
}
