//! A DEM scene as LAMMPS input: the data file of its column (`atom_style sphere`) and an
//! input script with the same contact law, walls, rotational resistance and frame cadence,
//! for the LAMMPS of Debian 12 (`apt-get install lammps`, version 20220106, the stable
//! release of 7 January 2022, with the GRANULAR and PYTHON packages).
//!
//! Sources: LAMMPS documentation of `pair_style granular` (hooke, damping mass_velocity,
//! tangential linear_history, rolling sds), `fix wall/gran`, `fix wall/gran/region`,
//! `fix python/invoke`, `read_data` (atom_style sphere: `id type diameter density x y z`).

use std::fmt::Write as _;

use super::contact::linear::{damping_ratio_from_restitution, dashpot_coefficient};
use super::scene::{DemScene, RotationalResistance};
use crate::scene::common::{SceneSpec, WallMotion, GRAVITY};

/// Where LAMMPS writes the frames, relative to the directory of the script: one file per
/// dump step, `frames/dump.STEP.txt`, and the final state, `final.dump`.
pub const DUMP_GLOB: &str = "frames/dump.*.txt";
pub const FINAL_DUMP: &str = "final.dump";
/// The per-atom columns of every dump (`dump custom`), in this order.
pub const DUMP_COLUMNS: &str = "id type radius mass x y z vx vy vz omegax omegay omegaz";

/// The files of an export: `column.data`, `in.talus` and, when the scene decays ω,
/// `omega_decay.py`.
#[derive(Debug, Clone, PartialEq)]
pub struct LammpsExport {
    pub data: String,
    pub input: String,
    pub python: Option<String>,
    /// Steps between two dumps (talus's frame cadence).
    pub dump_every: u64,
}

/// The simulated time the script runs for by default [s]: 1.5 × the estimated t_f plus
/// twice the §3.1 hold √(2 h_i / g) (talus stops by the §3.1 rest rule, which LAMMPS has no
/// counterpart of, so the script runs past where talus's estimate ends; `-var t_end` sets
/// another, e.g. the t_f of the talus run to compare with).
pub fn default_end_time_s(s: &DemScene) -> f64 {
    let e = s.estimate();
    1.5 * e.estimated_steps as f64 * e.dt_seconds
        + 2.0 * (2.0 * s.geometry.h_i_m() / GRAVITY).sqrt()
}

/// The half-width of the simulation box [m]: grains that leave it are lost (boundary f f f),
/// so it reaches 2.5 × the theory's runout past r_i at α_r = 20° (a low angle: a long
/// runout), and at least 3.5 r_i (the benchmark's box).
pub fn box_half_width_m(s: &DemScene) -> f64 {
    let g = &s.geometry;
    let r_f = g.r_i_m * talus_theory::cone_runout_ratio(g.aspect_ratio, 20.0);
    (g.r_i_m + 2.5 * (r_f - g.r_i_m)).max(3.5 * g.r_i_m)
}

/// The column as a LAMMPS data file: atom ids 1.. in the order given, one atom type,
/// diameter and density per atom, SI units, every number in its shortest round-trip form.
pub fn data_file(s: &DemScene, pos: &[[f64; 3]], radius: &[f64], title: &str) -> String {
    let w = box_half_width_m(s);
    let top = pos
        .iter()
        .zip(radius)
        .map(|(x, r)| x[2] + r)
        .fold(s.geometry.h_i_m(), f64::max);
    let num = crate::output::number::f64_text;
    let mut t = format!(
        "LAMMPS data file: {title}\n\n{} atoms\n1 atom types\n\n{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\nAtoms # sphere\n\n",
        pos.len(),
        num(-w),
        num(w),
        num(-w),
        num(w),
        num(-s.material.diameter_m),
        num(2.0 * top + 4.0 * s.material.diameter_m),
    );
    for (k, (x, r)) in pos.iter().zip(radius).enumerate() {
        let _ = writeln!(
            t,
            "{} 1 {} {} {} {} {}",
            k + 1,
            num(2.0 * r),
            num(s.material.density_kg_per_m3),
            num(x[0]),
            num(x[1]),
            num(x[2])
        );
    }
    t
}

/// The contact coefficients of one contact kind in `pair granular` / `fix wall/gran granular`
/// terms.
struct Coeffs {
    k_n: f64,
    /// η_n0 of `damping mass_velocity`: η_n = η_n0 m_eff [1/s].
    eta_n0: f64,
    k_t: f64,
    mu: f64,
}

/// The `hooke … tangential … damping … [rolling …]` words of one contact kind.
fn granular_words(c: &Coeffs, x_gamma_t: f64, rolling: Option<(f64, f64, f64)>) -> String {
    let num = crate::output::number::f64_text;
    let tangential = if c.mu > 0.0 {
        format!(
            "tangential linear_history {} {} {}",
            num(c.k_t),
            num(x_gamma_t),
            num(c.mu)
        )
    } else {
        "tangential linear_nohistory 0.0 0.0".to_string()
    };
    let mut w = format!(
        "hooke {} {} {tangential} damping mass_velocity",
        num(c.k_n),
        num(c.eta_n0)
    );
    if let Some((k_r, g_r, mu_r)) = rolling {
        let _ = write!(w, " rolling sds {} {} {}", num(k_r), num(g_r), num(mu_r));
    }
    w
}

/// The input script and the data file of scene `s` with the column (`pos`, `radius`).
/// `scene_label` names the scene in the script's header.
pub fn export(s: &DemScene, pos: &[[f64; 3]], radius: &[f64], scene_label: &str) -> LammpsExport {
    let num = crate::output::number::f64_text;
    let m = &s.material;
    let c = &s.contact;
    let fx = &s.effects;
    let dt = s.dt_s();
    let mass = s.grain_mass_kg();
    let beta = if fx.damping {
        damping_ratio_from_restitution(m.restitution)
    } else {
        0.0
    };
    // η = 2 β √(m_eff k_n) (Tsuji et al. 1992; `contact::linear::dashpot_coefficient`), and LAMMPS's
    // mass_velocity damping is η = η_n0 m_eff, so η_n0 = η / m_eff at the mean grain's m_eff:
    // m/2 for two grains, m for a grain on a wall (infinite mass).
    let eta0 = |k_n: f64, m_eff: f64, on: bool| {
        if on {
            dashpot_coefficient(beta, m_eff, k_n) / m_eff
        } else {
            0.0
        }
    };
    let friction = |phi: f64| {
        if fx.tangential_friction && phi > 0.0 {
            phi.to_radians().tan()
        } else {
            0.0
        }
    };
    let k = |v: f64| s.contact_stiffness(v);
    let grain = Coeffs {
        k_n: k(c.k_n_n_per_m),
        eta_n0: eta0(k(c.k_n_n_per_m), mass / 2.0, true),
        k_t: k(c.k_s_n_per_m),
        mu: friction(m.friction_deg),
    };
    let floor = Coeffs {
        k_n: k(c.floor.k_n_n_per_m),
        eta_n0: eta0(k(c.floor.k_n_n_per_m), mass, c.floor.damped),
        k_t: k(c.floor.k_s_n_per_m),
        mu: friction(c.floor.friction_deg),
    };
    // The cylinder: undamped whatever the scene says (see the script's limits).
    let cylinder = Coeffs {
        k_n: k(c.cylinder.k_n_n_per_m),
        eta_n0: 0.0,
        k_t: k(c.cylinder.k_s_n_per_m),
        mu: friction(c.cylinder.friction_deg),
    };
    let x_gamma_t = c.tangential_damping_fraction;
    // Rolling: μ_roll = μ_r; k_roll = the contact's k_n and γ_roll its critical value, so that
    // the SDS spring stops a relative rotation within about a contact duration, as model A
    // stops it at once: the rolling mode R_eff² k_roll against the reduced moment of inertia
    // I* = m* R_eff² (m* = 0.8 m for two equal grains, I* = I/2 = 0.2 m R² with R_eff = R/2;
    // m* = 0.4 m on a wall, I* = I, R_eff = R) has ω² = k_roll / m* ≤ 2.5 k_n/m, of the normal
    // mode's order (2 k_n/m), and is critically damped at γ_roll = 2 √(m* k_roll).
    let rolling = |co: &Coeffs, m_star: f64| match fx.rotational_resistance {
        RotationalResistance::RollingFriction { coefficient, .. } if coefficient > 0.0 => {
            Some((co.k_n, 2.0 * (m_star * co.k_n).sqrt(), coefficient))
        }
        // The same model term by term: talus's k_r and γ_r (for grains of the mean mass).
        RotationalResistance::RollingSpringDashpot {
            coefficient,
            stiffness_ratio,
            damping_ratio,
        } if coefficient > 0.0 => {
            let k_r = stiffness_ratio * co.k_n;
            Some((
                k_r,
                damping_ratio * 2.0 * (m_star * k_r).sqrt(),
                coefficient,
            ))
        }
        _ => None,
    };
    let pair_words = granular_words(&grain, x_gamma_t, rolling(&grain, 0.8 * mass));
    let floor_words = granular_words(&floor, x_gamma_t, rolling(&floor, 0.4 * mass));
    let cyl_words = granular_words(&cylinder, x_gamma_t, rolling(&cylinder, 0.4 * mass));
    let decay = fx
        .rotational_resistance
        .decay_rate_per_s(dt)
        .filter(|g| *g > 0.0);
    let est = s.estimate();
    let t_f_est = est.estimated_steps as f64 * est.dt_seconds;
    let frames = s.output.frames.max(2) as f64;
    let every = ((t_f_est / (frames - 1.0)) / dt).round().max(1.0) as u64;
    let (u_r, midi) = s.wall_speed();
    let skin = s.numerics.skin_fraction * m.diameter_m;
    let g = &s.geometry;

    let mut t = String::new();
    let mut line = |l: &str| {
        t.push_str(l);
        t.push('\n');
    };
    line(&format!(
        "# talus export lammps: scene `{scene_label}` ({} grains, a = {}, r_i = {} m), talus {}.",
        pos.len(),
        num(g.aspect_ratio),
        num(g.r_i_m),
        env!("CARGO_PKG_VERSION")
    ));
    line("# Written for LAMMPS 7 Jan 2022 (Debian 12's `lammps`, 20220106) with GRANULAR and PYTHON.");
    line("#   lmp -in in.talus                      (one core)");
    line("#   mpirun -np 64 lmp -in in.talus        (MPI: the column is split into boxes)");
    line("#   lmp -in in.talus -var t_end 0.5       (another end time [s])");
    line(
        "# Then: talus import lammps --scene SCENE.toml frames/dump.*.txt final.dump --out RUN_DIR",
    );
    line("#");
    line("# The physics is talus's (sims/src/dem), term by term:");
    line("# - Grains: spheres of the data file, I = 2/5 m R^2 (both codes); gravity g = 9.81 m/s^2 along -z.");
    line("# - Normal: F_n = k_n delta + eta_n v_n (linear spring-dashpot, PFC linear model). talus maps the");
    line("#   restitution e to the critical damping ratio beta = -ln e / sqrt(pi^2 + ln^2 e) and the dashpot");
    line("#   eta_n = 2 beta sqrt(m_eff k_n) (Tsuji et al. 1992; sims/src/dem/contact/linear.rs).");
    line("#   pair granular's `damping mass_velocity` is eta_n = eta_n0 m_eff, so eta_n0 = 2 beta sqrt(k_n / m_eff)");
    line("#   with m_eff = m/2 between two grains and m on a wall, m the mean grain's mass:");
    line(&format!(
        "#   e = {}, beta = {}, m = {} kg.",
        num(m.restitution),
        num(beta),
        num(mass)
    ));
    line("# - Tangential: an incremental spring k_t with history, rotated into the tangent plane keeping its");
    line("#   magnitude, a dashpot eta_t = x_gamma_t eta_n, and the Coulomb cap mu |F_n| (tangential");
    line("#   linear_history k_t x_gamma_t mu).");
    line("# - Floor z = 0: the same law with the floor's k_n, k_t, friction (fix wall/gran granular).");
    line("# - Cylinder: r(t) = r_i + u_r t (Eq. 19 of the paper with d_p = d), frictionless, a region whose");
    line("#   radius is the variable R (fix wall/gran/region).");
    line("# - Rotational resistance:");
    match fx.rotational_resistance {
        RotationalResistance::RollingFriction { coefficient, .. } if coefficient > 0.0 => {
            line(&format!(
                "#   talus: rolling friction mu_r = {}: a torque mu_r R_eff F_n against the relative rotation at",
                num(coefficient)
            ));
            line("#   each contact, limited so that it cannot reverse it within a step (Ai et al. 2011, Powder");
            line("#   Technol. 206, 269, model A, the constant directional torque). Here: `rolling sds k_roll gamma_roll");
            line("#   mu_roll` (Ai et al.'s model C, elastic-plastic spring-dashpot) with mu_roll = mu_r, whose plastic");
            line("#   limit mu_roll R_eff |F_n| is the same torque while a contact rolls steadily. They differ at rest and");
            line("#   on reversal: model A stops a relative rotation below the limit within one step and stores");
            line("#   nothing; SDS holds it with a spring and gives the spring's torque back. k_roll = the contact's k_n");
            line("#   and gamma_roll its critical value 2 sqrt(m* k_roll) [N s/m] (m* = 0.8 m between two grains, 0.4 m");
            line("#   on a wall: the reduced moment of inertia over R_eff^2) make that spring as stiff as the normal one");
            line("#   and stop a rotation within about a contact duration, the nearest SDS comes to model A at this dt.");
            line("#   talus's torque opposes the whole relative rotation, twist included; SDS resists rolling only.");
        }
        RotationalResistance::RollingSpringDashpot {
            coefficient,
            stiffness_ratio,
            damping_ratio,
        } if coefficient > 0.0 => {
            line(&format!(
                "#   talus: rolling spring-dashpot (Ai et al. 2011, Powder Technol. 206, 269, model C), mu_r = {},",
                num(coefficient)
            ));
            line(&format!(
                "#   k_r = {} k_n, gamma_r = {} x critical 2 sqrt(m* k_r) (m* = 0.8 m between two grains, 0.4 m on a",
                num(stiffness_ratio),
                num(damping_ratio)
            ));
            line("#   wall). Here: `rolling sds k_roll gamma_roll mu_roll`, the same model term by term. LAMMPS");
            line("#   rotates the rolling displacement into the tangent plane only when its normal part is positive,");
            line("#   talus always does; talus computes m* per pair (the same for equal grains).");
        }
        RotationalResistance::Off => {
            line("#   off: free rotation, nothing added.");
        }
        _ if decay.is_none() => {
            line("#   a factor of 1 (or a rate of 0): free rotation, nothing added.");
        }
        _ => {}
    }
    if let Some(gam) = decay {
        line(&format!(
            "#   talus: d(omega)/dt = -gamma omega with gamma = {} 1/s (at dt = {} s: omega <- {} omega per step).",
            num(gam),
            num(dt),
            num((-gam * dt).exp())
        ));
        line("#   LAMMPS has no built-in for it. omega_decay.py scales every omega by that factor at the end of");
        line("#   each step (fix python/invoke, end_of_step), as talus does after its step; it needs the lammps");
        line("#   Python module (Debian: apt-get install python3-lammps; python3-numpy makes it fast on large");
        line("#   columns).");
    }
    line("#");
    line("# Known limits of this LAMMPS version against talus (all measured or read in its documentation):");
    line("# - fix wall/gran/region treats a region whose size is a variable as a static wall in its dashpot (its");
    line("#   velocity is taken as zero), so a damped cylinder would brake the grains it pushes; the cylinder is");
    line("#   therefore undamped. talus damps against the moving wall unless contact.cylinder.damped = false:");
    if c.cylinder.damped && fx.damping && s.wall.motion == WallMotion::Radial {
        line("#   THIS scene damps its cylinder, so here the two codes differ at the wall (set");
        line("#   contact.cylinder.damped = false in the scene for the same physics).");
    } else {
        line("#   this scene's cylinder is undamped, as here.");
    }
    line("# - On sliding, LAMMPS keeps in the tangential spring the capped force minus the dashpot, talus the");
    line("#   capped force itself: the two differ by eta_t v_t while a contact slides.");
    line("# - mass_velocity damping is eta_n0 m_eff: exact for grains of one size; with a diameter spread the");
    line("#   dashpot of a pair scales with m_eff and not with sqrt(m_eff) as talus's.");
    line("# - LAMMPS integrates with velocity Verlet (fix nve/sphere) at talus's dt; both sum forces in other");
    line("#   orders, so trajectories part at round-off and then, granular flow being chaotic, grow apart over");
    line("#   contact times: compare deposits, and positions only over the first few contact durations.");
    line("# - There is no rest rule: the run ends at t_end (talus stops by the paper's 3.1 rule).");
    line("");
    line("units           si");
    line("atom_style      sphere");
    line("atom_modify     map array");
    line("boundary        f f f");
    line("newton          off");
    line("comm_modify     vel yes");
    line("read_data       column.data");
    line(&format!("variable        dt equal {}", num(dt)));
    line(&format!(
        "variable        t_end index {}",
        num(default_end_time_s(s))
    ));
    line(&format!("variable        r_i equal {}", num(g.r_i_m)));
    line(&format!(
        "variable        u_r equal {}   # I = {} (Eq. 19)",
        num(u_r),
        num(midi)
    ));
    line("timestep        ${dt}");
    line(&format!(
        "neighbor        {} bin    # skin = numerics.skin_fraction x d",
        num(skin)
    ));
    line("neigh_modify    delay 0 every 1 check yes");
    line("pair_style      granular");
    line(&format!("pair_coeff      * * {pair_words}"));
    line(&format!(
        "fix             grav all gravity {} vector 0 0 -1",
        num(GRAVITY)
    ));
    line("fix             integrate all nve/sphere");
    line(&format!(
        "fix             floor all wall/gran granular {floor_words} zplane 0.0 NULL"
    ));
    if s.wall.motion == WallMotion::Radial {
        line("variable        R equal v_r_i+v_u_r*time");
        line("region          cylinder cylinder z 0 0 v_R INF INF side in units box");
        line(&format!(
            "fix             cylinder all wall/gran/region granular {cyl_words} region cylinder"
        ));
    } else {
        line("# wall.motion = \"release\": the cylinder is gone at t = 0.");
    }
    if let Some(alpha) = fx.local_damping_on() {
        // After gravity and the walls: post_force fixes act in the order they are defined,
        // and talus damps the whole unbalanced force, gravity and walls included, as PFC does.
        line("# effects.local_damping: Cundall's local damping of the summed force and torque, the same law");
        line("# (F_k - alpha |F_k| sign(v_k)); defined after gravity and the walls so that it sees them all. It");
        line("# needs a LAMMPS with fix damping/cundall (GRANULAR package; `lmp -h` lists it).");
        line(&format!(
            "fix             local_damping all damping/cundall {} {}",
            num(alpha),
            num(alpha)
        ));
    }
    let python = decay.map(|gam| {
        line("python          omega_decay source omega_decay.py");
        line(&format!(
            "variable        omega_factor equal {}",
            num((-gam * dt).exp())
        ));
        line("fix             omega_decay all python/invoke 1 end_of_step omega_decay");
        omega_decay_py()
    });
    line(&format!(
        "variable        steps equal ceil(v_t_end/v_dt)\n\
         thermo_style    custom step time atoms ke cpu\n\
         thermo          {}",
        (every * 10).max(1000)
    ));
    line(&format!(
        "# Frames at talus's cadence: every t_f_est / (output.frames - 1) = {every} steps, from step 0\n\
         # (-var dump_every N for another)."
    ));
    line(&format!("variable        dump_every index {every}"));
    line("shell           mkdir frames");
    line(&format!(
        "dump            frames all custom ${{dump_every}} {DUMP_GLOB} {DUMP_COLUMNS}"
    ));
    line("dump_modify     frames sort id format float %.17g");
    line("run             ${steps}");
    line(&format!(
        "write_dump      all custom {FINAL_DUMP} {DUMP_COLUMNS} modify sort id format float %.17g"
    ));
    LammpsExport {
        data: data_file(s, pos, radius, scene_label),
        input: t,
        python,
        dump_every: every,
    }
}

/// `omega_decay.py`: ω ← f ω for every local atom (f = the script's `omega_factor`).
fn omega_decay_py() -> String {
    "# talus export lammps: the angular-velocity decay d(omega)/dt = -gamma omega, which LAMMPS has no\n\
     # built-in for, as omega <- f omega at the end of each step with f = exp(-gamma dt) (the script's\n\
     # variable omega_factor). Called by `fix python/invoke 1 end_of_step omega_decay`. With numpy in\n\
     # the Python LAMMPS embeds (Debian: python3-numpy) the arrays are scaled in place, else atom by\n\
     # atom; both give the same bits.\n\
     from lammps import lammps\n\
     try:\n\
     \x20   import numpy\n\
     except ImportError:\n\
     \x20   numpy = None\n\
     \n\
     def omega_decay(ptr):\n\
     \x20   lmp = lammps(ptr=ptr)\n\
     \x20   f = lmp.extract_variable(\"omega_factor\", None, 0)\n\
     \x20   n = lmp.extract_global(\"nlocal\")\n\
     \x20   if numpy is not None:\n\
     \x20       w = lmp.numpy.extract_atom(\"omega\", nelem=n, dim=3)\n\
     \x20       w *= f\n\
     \x20       return\n\
     \x20   w = lmp.extract_atom(\"omega\")\n\
     \x20   for i in range(n):\n\
     \x20       w[i][0] *= f\n\
     \x20       w[i][1] *= f\n\
     \x20       w[i][2] *= f\n"
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(extra: &str) -> DemScene {
        toml::from_str(&format!(
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 5.68e-3\n{extra}"
        ))
        .unwrap()
    }

    /// The benchmark's params.lmp computes γ_n = 2 β' √(k_n/m_eff) / √(1 + β'²) with
    /// β' = −ln e / π (an independent form of the same mapping): for Table 1's k_n = 14 500 N/m,
    /// d = 0.32 mm, ρ = 2650, e = 0.75 between two grains.
    #[test]
    fn damping_matches_the_benchmarks_independent_formula() {
        let s = scene("");
        let x = export(&s, &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
        let m = 2650.0 * std::f64::consts::PI / 6.0 * 0.32e-3f64.powi(3);
        let bp = -(0.75f64).ln() / std::f64::consts::PI;
        let gn = 2.0 * bp * (14_500.0 / (m / 2.0)).sqrt() / (1.0 + bp * bp).sqrt();
        let line = x
            .input
            .lines()
            .find(|l| l.starts_with("pair_coeff"))
            .unwrap();
        let eta0: f64 = line.split_whitespace().nth(5).unwrap().parse().unwrap();
        assert!((eta0 / gn - 1.0).abs() < 1e-12, "{eta0} vs {gn}");
        // The default per-step factor decays ω: the script calls the Python fix.
        assert!(x.python.is_some() && x.input.contains("python/invoke"));
    }

    #[test]
    fn rolling_friction_becomes_rolling_sds_and_off_adds_nothing() {
        let s = scene("[effects]\nrotational_resistance = { model = \"rolling_friction\", coefficient = 0.1 }\n");
        let x = export(&s, &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
        assert!(x.input.contains("rolling sds 14500 "), "{}", x.input);
        assert!(x.python.is_none());
        let s = scene("[effects]\nrotational_resistance = { model = \"off\" }\n");
        let x = export(&s, &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
        assert!(!x
            .input
            .lines()
            .any(|l| !l.starts_with('#') && l.contains("rolling")));
        assert!(x.python.is_none() && !x.input.contains("python/invoke"));
    }

    /// Rolling friction with a decay: the SDS rolling term and the Python decay, with the
    /// factor exp(−γ Δt) of talus's step.
    #[test]
    fn rolling_friction_with_a_decay_exports_both() {
        let s = scene("[effects]\nrotational_resistance = { model = \"rolling_friction\", coefficient = 0.06, decay_rate_per_s = 1e4 }\n");
        let x = export(&s, &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
        assert!(x.input.contains("rolling sds 14500 "), "{}", x.input);
        assert!(x.python.is_some() && x.input.contains("python/invoke"));
        let f = (-1e4 * s.dt_s()).exp();
        let num = crate::output::number::f64_text;
        assert!(
            x.input.contains(&format!("omega_factor equal {}", num(f))),
            "{}",
            x.input
        );
    }

    /// Local damping becomes `fix damping/cundall α α`, after gravity and both walls; without
    /// it, or at α = 0, no such fix is written.
    #[test]
    fn local_damping_becomes_fix_damping_cundall_after_the_forces_it_damps() {
        let s = scene("[effects]\nlocal_damping = 0.28\n");
        let x = export(&s, &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
        let at = |w: &str| x.input.lines().position(|l| l.starts_with(w)).unwrap();
        let damp = at("fix             local_damping all damping/cundall 0.28 0.28");
        assert!(damp > at("fix             grav") && damp > at("fix             cylinder"));
        for off in ["", "[effects]\nlocal_damping = 0\n"] {
            let x = export(&scene(off), &[[0.0, 0.0, 1.6e-4]], &[1.6e-4], "t");
            assert!(!x.input.contains("damping/cundall"), "{off}");
        }
    }

    /// The data file reads back (sims::dem::lammps) to the same grains, bit for bit.
    #[test]
    fn the_data_file_round_trips() {
        let s = scene("");
        let pos = [[1.0e-3, -2.0e-3 / 3.0, 1.6e-4], [0.1e-3, 0.2e-3, 4.8e-4]];
        let radius = [1.6e-4, 1.6e-4 * 1.01];
        let x = export(&s, &pos, &radius, "t");
        let g = super::super::lammps::parse(&x.data).unwrap();
        assert_eq!(g.pos, pos.to_vec());
        assert_eq!(g.radius, radius.to_vec());
        assert_eq!(g.density, 2650.0);
    }
}
