//! The structures of a design (controller.md §4, §6b, §6c): which control law and observer,
//! and so which synthesis and which certificate.

/// The structure of a design: which control law and observer, and so which certificate
/// (controller.md §4, §6b, §6c). Parsed once from its name (in a record, a gains file or on the
/// command line); an unknown name is an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Structure {
    /// Law (2), observer (4) with the coupling −(γ/α) z2: the paper's, certified by (27a–c).
    Paper,
    /// Law (2), observer (4w) with −(γ/α) M(q) z2: the inertia-weighted design of §6b,
    /// certified by (6w).
    Weighted,
    /// Law (2m) with K1 = k1 M(q), the generalised-momentum observer (4m) of §6c, certified by
    /// (6m) and the exact one-step maps of §7. The default.
    Momentum,
}

impl Structure {
    /// Every structure, the default first.
    pub const ALL: [Structure; 3] = [Structure::Momentum, Structure::Weighted, Structure::Paper];

    /// The name on the command line, in design records and in gains files.
    pub fn name(self) -> &'static str {
        match self {
            Structure::Paper => "paper",
            Structure::Weighted => "weighted",
            Structure::Momentum => "momentum",
        }
    }

    /// The structure called `name`, if any.
    pub fn from_name(name: &str) -> Option<Structure> {
        Structure::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl std::fmt::Display for Structure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
