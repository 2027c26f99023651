//! The structures of a design as data (controller.md §4, §6b, §6c): the name, parsed once, and
//! what the controller and the certificate read of it, the shape of its gains and its
//! observer's coupling. What the design pipeline does with a structure (its synthesis, its
//! budget, its certificate's conditions) is `design::structure`, one module per structure.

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

    /// The shape of its gains: (2) with (4)/(4w), (5) for the paper's and the weighted
    /// structure, (2m) with (4m) for the momentum structure.
    pub fn shape(self) -> GainsShape {
        match self {
            Structure::Paper | Structure::Weighted => GainsShape::Observer,
            Structure::Momentum => GainsShape::Momentum,
        }
    }

    /// The weight W of its observer's coupling term −(γ/α) W z2: M(q) in (4w), I in (4) and
    /// (4m).
    pub fn coupling(self) -> Coupling {
        match self {
            Structure::Weighted => Coupling::Mass,
            Structure::Paper | Structure::Momentum => Coupling::Identity,
        }
    }
}

impl std::fmt::Display for Structure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The shape of a structure's gains: which of [`crate::controller::Gains`]' variants holds
/// them, and so which keys its records and gains files have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainsShape {
    /// Λ, K1, L, K2, γ, α, ε ([`crate::controller::ObserverGains`]): the law (2) with the
    /// observer (4)/(4w), (5).
    Observer,
    /// Λ, k1, A, B, γ, α, ε ([`crate::controller::MomentumGains`]): the law (2m) with the
    /// observer (4m).
    Momentum,
}

/// W in the observer's coupling term −(γ/α) W z2 (the `controller` module's step 5), which for
/// the law (2) is also the weight of z2 in V: γ z2ᵀz2 (5) or γ z2ᵀM z2 (§6b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// W = I: (4) and (4m).
    Identity,
    /// W = M(q): (4w).
    Mass,
}
