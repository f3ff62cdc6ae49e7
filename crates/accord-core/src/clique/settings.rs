//! Plumbing shared by the solvers' settings structs: how a field type reads and writes a
//! [`SettingValue`], the range checks of `validate`, and [`impl_solver_settings!`], which
//! writes [`SolverSettings`](super::SolverSettings) from a field list so that each solver
//! states its fields, one-line docs and ranges once.

use super::{setting_bool, setting_f64, setting_u64, setting_usize, CliqueError, SettingValue};

/// A settings field type: how it is shown by `fields()` and parsed by `set()`.
pub(crate) trait SettingField: Sized + Copy {
    /// The field's current value.
    fn to_value(self) -> SettingValue;
    /// Parses `v` for the field `name`.
    fn from_value(name: &'static str, v: SettingValue) -> Result<Self, CliqueError>;
}

impl SettingField for usize {
    fn to_value(self) -> SettingValue {
        SettingValue::Int(self as i64)
    }
    fn from_value(name: &'static str, v: SettingValue) -> Result<Self, CliqueError> {
        setting_usize(name, v)
    }
}

impl SettingField for u64 {
    fn to_value(self) -> SettingValue {
        SettingValue::Int(self as i64)
    }
    fn from_value(name: &'static str, v: SettingValue) -> Result<Self, CliqueError> {
        setting_u64(name, v)
    }
}

impl SettingField for f64 {
    fn to_value(self) -> SettingValue {
        SettingValue::Float(self)
    }
    fn from_value(name: &'static str, v: SettingValue) -> Result<Self, CliqueError> {
        setting_f64(name, v)
    }
}

impl SettingField for bool {
    fn to_value(self) -> SettingValue {
        SettingValue::Bool(self)
    }
    fn from_value(name: &'static str, v: SettingValue) -> Result<Self, CliqueError> {
        setting_bool(name, v)
    }
}

/// Implements [`SolverSettings`](super::SolverSettings) for a settings struct from its field
/// list: `fields()` in the listed order with the listed docs, `set()` by field name (the
/// field's type decides the accepted [`SettingValue`]s, see [`SettingField`]), an
/// `UnknownSetting` error naming every field, and `validate()` from the given block, with
/// the settings bound to the given name.
///
/// ```ignore
/// impl_solver_settings!(PelilloSettings, "pelillo", [
///     max_iter, "most replicator steps";
///     tol, "stop when the l1 change of x is below tol";
/// ], |s| {
///     check_count("max_iter", s.max_iter)?;
///     nonneg("tol", s.tol)
/// });
/// ```
macro_rules! impl_solver_settings {
    ($ty:ty, $solver:literal, [$($field:ident, $doc:literal;)*], |$s:ident| $validate:block) => {
        impl $crate::clique::SolverSettings for $ty {
            fn fields(
                &self,
            ) -> Vec<(&'static str, $crate::clique::SettingValue, &'static str)> {
                vec![$((
                    stringify!($field),
                    $crate::clique::settings::SettingField::to_value(self.$field),
                    $doc,
                )),*]
            }
            fn set(
                &mut self,
                name: &str,
                v: $crate::clique::SettingValue,
            ) -> Result<(), $crate::clique::CliqueError> {
                match name {
                    $(stringify!($field) => {
                        self.$field = $crate::clique::settings::SettingField::from_value(
                            stringify!($field),
                            v,
                        )?;
                    })*
                    _ => {
                        return Err($crate::clique::settings::unknown(
                            $solver,
                            name,
                            &self.fields(),
                        ))
                    }
                }
                Ok(())
            }
            fn validate(&self) -> Result<(), $crate::clique::CliqueError> {
                let $s = self;
                $validate
            }
        }
    };
}
pub(crate) use impl_solver_settings;

/// `Err(InvalidSetting)` unless `lo <op> v <op> hi` (open or closed ends as given).
pub(crate) fn check_f64(
    name: &'static str,
    v: f64,
    lo: f64,
    lo_open: bool,
    hi: f64,
    hi_open: bool,
    reason: &'static str,
) -> Result<(), CliqueError> {
    let ok_lo = if lo_open { v > lo } else { v >= lo };
    let ok_hi = if hi_open { v < hi } else { v <= hi };
    if v.is_finite() && ok_lo && ok_hi {
        Ok(())
    } else {
        Err(CliqueError::InvalidSetting {
            name,
            value: v.to_string(),
            reason,
        })
    }
}

/// `Err(InvalidSetting)` unless `v` is finite and `>= 0`.
pub(crate) fn nonneg(name: &'static str, v: f64) -> Result<(), CliqueError> {
    check_f64(name, v, 0.0, false, f64::MAX, false, "must be >= 0")
}

/// `Err(InvalidSetting)` unless `v` is finite and `> 0`.
pub(crate) fn positive(name: &'static str, v: f64) -> Result<(), CliqueError> {
    check_f64(name, v, 0.0, true, f64::MAX, false, "must be > 0")
}

/// `Err(InvalidSetting)` unless `v` is in `[0, 1)`.
pub(crate) fn fraction(name: &'static str, v: f64) -> Result<(), CliqueError> {
    check_f64(name, v, 0.0, false, 1.0, true, "must be in [0, 1)")
}

/// `Err(InvalidSetting)` unless `v` is in `(0, 1)`.
pub(crate) fn open_unit(name: &'static str, v: f64) -> Result<(), CliqueError> {
    check_f64(name, v, 0.0, true, 1.0, true, "must be in (0, 1)")
}

/// `Err(InvalidSetting)` unless `v >= 1`.
pub(crate) fn check_count(name: &'static str, v: usize) -> Result<(), CliqueError> {
    if v >= 1 {
        Ok(())
    } else {
        Err(CliqueError::InvalidSetting {
            name,
            value: v.to_string(),
            reason: "must be at least 1",
        })
    }
}

/// The error for a setting name a solver does not have.
pub(crate) fn unknown(
    solver: &'static str,
    name: &str,
    fields: &[(&'static str, SettingValue, &'static str)],
) -> CliqueError {
    CliqueError::UnknownSetting {
        solver,
        name: name.to_string(),
        valid: fields.iter().map(|f| f.0).collect::<Vec<_>>().join(", "),
    }
}
