//! Constitutive laws of generalised Newtonian fluids: the apparent viscosity as a function of the
//! strain-rate magnitude,
//!
//! $$\boldsymbol\tau = 2\mu(\dot\gamma)\,\mathbf D, \qquad
//!   \mathbf D = \tfrac12(\nabla\mathbf u + \nabla\mathbf u^{\mathsf T}), \qquad
//!   \dot\gamma = \sqrt{2\,\mathbf D:\mathbf D}, \qquad
//!   |\boldsymbol\tau| = \sqrt{\tfrac12\,\boldsymbol\tau:\boldsymbol\tau} = \mu\dot\gamma,$$
//!
//! normalised so that in simple shear $u(y)$, $\dot\gamma = |u'|$ and $|\tau| = |\tau_{xy}|$.
//! A yield-stress material is yielded where $|\tau| > \tau_y$.
//!
//! * **Newtonian**: $\mu = \mu_N$.
//! * **Power law**: $\mu = K \max(\dot\gamma, \dot\gamma_\text{min})^{n-1}$; the floor
//!   $\dot\gamma_\text{min} > 0$ keeps $\mu$ finite and positive at rest.
//! * **Carreau**: $\mu = \mu_\infty + (\mu_0 - \mu_\infty)\,(1 + (\lambda\dot\gamma)^2)^{(n-1)/2}$.
//! * **Herschel–Bulkley** (yield stress $\tau_y$, consistency $K$, flow index $n$):
//!   $|\tau| = \tau_y + K\dot\gamma^n$ where yielded, $\dot\gamma = 0$ where $|\tau| \le \tau_y$;
//!   **Bingham** is $n = 1$ with plastic viscosity $\mu_p = K$. The ideal law has $\mu \to \infty$
//!   in unyielded regions, so it is always regularised (see [`Regularisation`]).
//!
//! Every law is one [`ViscosityLaw`]; [`Rheology`] is the closed set a case file can select, and
//! the same apparent viscosity is used for momentum, diagnostics and (later) lubrication.

mod shear_thinning;
mod yield_stress;

pub use shear_thinning::{Carreau, PowerLaw};
pub use yield_stress::{HerschelBulkley, Regularisation, RheologyError};

/// A generalised Newtonian constitutive law.
pub trait ViscosityLaw {
    /// The apparent viscosity $\mu(\dot\gamma)$ [Pa s] at strain-rate magnitude
    /// $\dot\gamma \ge 0$ [1/s]; finite and positive for every $\dot\gamma$, including 0.
    fn apparent_viscosity(&self, shear_rate: f64) -> f64;

    /// The yield stress $\tau_y$ [Pa] (0 for a fluid without one).
    fn yield_stress(&self) -> f64 {
        0.0
    }
}

/// The constitutive law of the fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rheology {
    /// Constant viscosity $\mu_N$ [Pa s].
    Newtonian {
        viscosity: f64,
    },
    PowerLaw(PowerLaw),
    Carreau(Carreau),
    /// Herschel–Bulkley, Bingham included ($n = 1$).
    HerschelBulkley(HerschelBulkley),
}

impl Rheology {
    /// The viscosity when it is constant (Newtonian), else `None`.
    pub fn constant_viscosity(&self) -> Option<f64> {
        match self {
            Rheology::Newtonian { viscosity } => Some(*viscosity),
            _ => None,
        }
    }

    /// A short name for tables and logs.
    pub fn name(&self) -> &'static str {
        match self {
            Rheology::Newtonian { .. } => "newtonian",
            Rheology::PowerLaw(_) => "power-law",
            Rheology::Carreau(_) => "carreau",
            Rheology::HerschelBulkley(hb) if hb.is_bingham() => "bingham",
            Rheology::HerschelBulkley(_) => "herschel-bulkley",
        }
    }
}

impl ViscosityLaw for Rheology {
    #[inline]
    fn apparent_viscosity(&self, shear_rate: f64) -> f64 {
        match self {
            Rheology::Newtonian { viscosity } => *viscosity,
            Rheology::PowerLaw(law) => law.apparent_viscosity(shear_rate),
            Rheology::Carreau(law) => law.apparent_viscosity(shear_rate),
            Rheology::HerschelBulkley(law) => law.apparent_viscosity(shear_rate),
        }
    }

    fn yield_stress(&self) -> f64 {
        match self {
            Rheology::HerschelBulkley(law) => law.yield_stress(),
            _ => 0.0,
        }
    }
}
