//! Method names, the [`Settings`] trait and [`MethodConfig`] (a method with its settings).
use super::fgm::FgmSettings;
use super::ga::GaSettings;
use super::ipfp::IpfpSettings;
use super::pm::PmSettings;
use super::rrwm::RrwmSettings;
use super::sgm::SgmSettings;
use super::sm::SmSettings;
use super::smac::SmacSettings;
use super::MatchingError;
use std::str::FromStr;

/// Settings of one matching method: every field is a number (counts are integral).
pub trait Settings {
    /// `(name, value, is_integer, one-line doc)` for every field, in declaration order.
    fn fields(&self) -> Vec<(&'static str, f64, bool, &'static str)>;
    /// Sets field `name`.
    ///
    /// # Errors
    /// [`MatchingError::UnknownSetting`] for a name not in [`Settings::fields`],
    /// [`MatchingError::InvalidSetting`] for a non-integral count.
    fn set(&mut self, name: &str, value: f64) -> Result<(), MatchingError>;
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`MatchingError::InvalidSetting`] naming the first bad field.
    fn validate(&self) -> Result<(), MatchingError>;
}

/// Implements [`Settings`] from a field list; `int` fields are `usize`, `float` ones `f64`.
macro_rules! impl_settings {
    ($ty:ty, $method:literal, [$($field:ident: $kind:ident, $doc:literal;)*], |$s:ident| $validate:block) => {
        impl $crate::matching::Settings for $ty {
            fn fields(&self) -> Vec<(&'static str, f64, bool, &'static str)> {
                vec![$((stringify!($field), self.$field as f64,
                    impl_settings!(@is_int $kind), $doc)),*]
            }
            fn set(&mut self, name: &str, value: f64) -> Result<(), $crate::matching::MatchingError> {
                match name {
                    $(stringify!($field) => {
                        self.$field = impl_settings!(@conv $kind, stringify!($field), value);
                    })*
                    _ => return Err($crate::matching::method::unknown_setting(
                        $method, name, &self.fields())),
                }
                Ok(())
            }
            fn validate(&self) -> Result<(), $crate::matching::MatchingError> {
                let $s = self;
                $validate
            }
        }
    };
    (@is_int int) => { true };
    (@is_int float) => { false };
    (@conv int, $name:expr, $v:expr) => { $crate::matching::method::to_count($name, $v)? };
    (@conv float, $name:expr, $v:expr) => { $v };
}
pub(crate) use impl_settings;

pub(crate) fn unknown_setting(
    method: &'static str,
    name: &str,
    fields: &[(&'static str, f64, bool, &'static str)],
) -> MatchingError {
    let valid: Vec<&str> = fields.iter().map(|f| f.0).collect();
    MatchingError::UnknownSetting {
        method,
        name: name.to_string(),
        valid: if valid.is_empty() {
            "none".into()
        } else {
            valid.join(", ")
        },
    }
}

pub(crate) fn to_count(name: &'static str, v: f64) -> Result<usize, MatchingError> {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v < 9.0e15 {
        Ok(v as usize)
    } else {
        Err(MatchingError::InvalidSetting {
            name,
            value: v,
            reason: "expected a non-negative integer",
        })
    }
}

/// `Ok` when `lo ≤ v ≤ hi` (`lo < v` when `open_lo`), else [`MatchingError::InvalidSetting`].
pub(crate) fn check(
    name: &'static str,
    v: f64,
    lo: f64,
    open_lo: bool,
    hi: f64,
    reason: &'static str,
) -> Result<(), MatchingError> {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        Err(MatchingError::InvalidSetting {
            name,
            value: v,
            reason,
        })
    }
}

/// `Ok` when the count is at least 1.
pub(crate) fn check_count(name: &'static str, v: usize) -> Result<(), MatchingError> {
    if v >= 1 {
        Ok(())
    } else {
        Err(MatchingError::InvalidSetting {
            name,
            value: v as f64,
            reason: "must be at least 1",
        })
    }
}

/// The matching methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Spectral matching (Leordeanu & Hebert 2005).
    Sm,
    /// Spectral matching with affine constraints (Cour, Srinivasan & Shi 2006).
    Smac,
    /// Integer projected fixed point from the uniform start (Leordeanu et al. 2009, IPFP-U).
    Ipfp,
    /// IPFP started from the SM solution (IPFP-S).
    IpfpS,
    /// Reweighted random walks (Cho, Lee & Lee 2010).
    Rrwm,
    /// Graduated assignment (Gold & Rangarajan 1996).
    Ga,
    /// Probabilistic matching (Zass & Shashua 2008).
    Pm,
    /// Seeded graph matching without seeds, i.e. FAQ (Lyzinski et al. 2015).
    Sgm,
    /// Factorized graph matching for undirected graphs (Zhou & De la Torre 2012, FGM-U).
    FgmU,
    /// Factorized graph matching for directed graphs (Zhou & De la Torre 2016, FGM-D).
    FgmD,
}

impl Method {
    /// Every method, in listing order.
    pub const ALL: &'static [Method] = &[
        Method::Sm,
        Method::Smac,
        Method::Ipfp,
        Method::IpfpS,
        Method::Rrwm,
        Method::Ga,
        Method::Pm,
        Method::Sgm,
        Method::FgmU,
        Method::FgmD,
    ];

    /// The name used by the Python API and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            Method::Sm => "sm",
            Method::Smac => "smac",
            Method::Ipfp => "ipfp",
            Method::IpfpS => "ipfp-s",
            Method::Rrwm => "rrwm",
            Method::Ga => "ga",
            Method::Pm => "pm",
            Method::Sgm => "sgm",
            Method::FgmU => "fgm-u",
            Method::FgmD => "fgm-d",
        }
    }

    /// All method names.
    pub fn names() -> Vec<&'static str> {
        Method::ALL.iter().map(|m| m.name()).collect()
    }
}

impl FromStr for Method {
    type Err = MatchingError;
    /// A name of [`Method::names`]; `"ipfp-u"` is accepted for `"ipfp"` and `"fgm"` for
    /// `"fgm-d"`.
    fn from_str(s: &str) -> Result<Method, MatchingError> {
        match s {
            "ipfp-u" => return Ok(Method::Ipfp),
            "fgm" => return Ok(Method::FgmD),
            _ => {}
        }
        Method::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| MatchingError::UnknownMethod(s.to_string()))
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A method together with its settings.
#[derive(Clone, Debug, PartialEq)]
pub enum MethodConfig {
    /// [`Method::Sm`].
    Sm(SmSettings),
    /// [`Method::Smac`].
    Smac(SmacSettings),
    /// [`Method::Ipfp`].
    Ipfp(IpfpSettings),
    /// [`Method::IpfpS`] (its SM start uses [`SmSettings::default`]).
    IpfpS(IpfpSettings),
    /// [`Method::Rrwm`].
    Rrwm(RrwmSettings),
    /// [`Method::Ga`].
    Ga(GaSettings),
    /// [`Method::Pm`].
    Pm(PmSettings),
    /// [`Method::Sgm`].
    Sgm(SgmSettings),
    /// [`Method::FgmU`].
    FgmU(FgmSettings),
    /// [`Method::FgmD`].
    FgmD(FgmSettings),
}

impl MethodConfig {
    /// `method` with its default settings.
    pub fn default_for(method: Method) -> MethodConfig {
        match method {
            Method::Sm => MethodConfig::Sm(SmSettings::default()),
            Method::Smac => MethodConfig::Smac(SmacSettings::default()),
            Method::Ipfp => MethodConfig::Ipfp(IpfpSettings::default()),
            Method::IpfpS => MethodConfig::IpfpS(IpfpSettings::default()),
            Method::Rrwm => MethodConfig::Rrwm(RrwmSettings::default()),
            Method::Ga => MethodConfig::Ga(GaSettings::default()),
            Method::Pm => MethodConfig::Pm(PmSettings::default()),
            Method::Sgm => MethodConfig::Sgm(SgmSettings::default()),
            Method::FgmU => MethodConfig::FgmU(FgmSettings::default()),
            Method::FgmD => MethodConfig::FgmD(FgmSettings::default()),
        }
    }

    /// The method.
    pub fn method(&self) -> Method {
        match self {
            MethodConfig::Sm(_) => Method::Sm,
            MethodConfig::Smac(_) => Method::Smac,
            MethodConfig::Ipfp(_) => Method::Ipfp,
            MethodConfig::IpfpS(_) => Method::IpfpS,
            MethodConfig::Rrwm(_) => Method::Rrwm,
            MethodConfig::Ga(_) => Method::Ga,
            MethodConfig::Pm(_) => Method::Pm,
            MethodConfig::Sgm(_) => Method::Sgm,
            MethodConfig::FgmU(_) => Method::FgmU,
            MethodConfig::FgmD(_) => Method::FgmD,
        }
    }

    /// The settings, to read.
    pub fn settings(&self) -> &dyn Settings {
        match self {
            MethodConfig::Sm(s) => s,
            MethodConfig::Smac(s) => s,
            MethodConfig::Ipfp(s) | MethodConfig::IpfpS(s) => s,
            MethodConfig::Rrwm(s) => s,
            MethodConfig::Ga(s) => s,
            MethodConfig::Pm(s) => s,
            MethodConfig::Sgm(s) => s,
            MethodConfig::FgmU(s) | MethodConfig::FgmD(s) => s,
        }
    }

    /// The settings, to change by name.
    pub fn settings_mut(&mut self) -> &mut dyn Settings {
        match self {
            MethodConfig::Sm(s) => s,
            MethodConfig::Smac(s) => s,
            MethodConfig::Ipfp(s) | MethodConfig::IpfpS(s) => s,
            MethodConfig::Rrwm(s) => s,
            MethodConfig::Ga(s) => s,
            MethodConfig::Pm(s) => s,
            MethodConfig::Sgm(s) => s,
            MethodConfig::FgmU(s) | MethodConfig::FgmD(s) => s,
        }
    }
}
