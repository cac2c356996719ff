//! Small value types of the experiment schema that check themselves.
//!
//! Each type validates in its `Deserialize` impl, so a bad value is reported
//! by the YAML parser with its line and column (`failure.predeployment[1]:
//! probability must be in [0, 1], got 1.5 at line 6 column 31`), and each
//! round-trips through `Display`/`FromStr`/`Serialize`.

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// A probability: finite and in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
pub struct Probability(f64);

impl Probability {
    /// Checks a number.
    pub fn new(p: f64) -> Result<Self, String> {
        if p.is_finite() && (0.0..=1.0).contains(&p) {
            Ok(Probability(p))
        } else {
            Err(format!("probability must be in [0, 1], got {p}"))
        }
    }
    /// The number.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl Serialize for Probability {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.0)
    }
}

struct ProbabilityVisitor;
impl Visitor<'_> for ProbabilityVisitor {
    type Value = Probability;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a probability in [0, 1]")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Probability, E> {
        Probability::new(v).map_err(E::custom)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Probability, E> {
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Probability, E> {
        self.visit_f64(v as f64)
    }
}

impl<'de> Deserialize<'de> for Probability {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_f64(ProbabilityVisitor)
    }
}

/// One probability for every robot, or a list with one per robot.
#[derive(Debug, Clone, PartialEq)]
pub enum PerRobot {
    /// The same probability for all robots.
    All(Probability),
    /// One probability per robot (the list's length must equal `robots.count`).
    Each(Vec<Probability>),
}

impl Default for PerRobot {
    fn default() -> Self {
        PerRobot::All(Probability(0.0))
    }
}

impl PerRobot {
    /// The per-robot probabilities for `n` robots, or the length mismatch.
    pub fn for_robots(&self, n: usize) -> Result<Vec<f64>, String> {
        match self {
            PerRobot::All(p) => Ok(vec![p.get(); n]),
            PerRobot::Each(v) if v.len() == n => Ok(v.iter().map(|p| p.get()).collect()),
            PerRobot::Each(v) => Err(format!(
                "has {} probabilities but robots.count is {n}: give one per robot, or a single number for all",
                v.len()
            )),
        }
    }
    /// True if every probability is zero.
    pub fn is_zero(&self) -> bool {
        match self {
            PerRobot::All(p) => p.get() == 0.0,
            PerRobot::Each(v) => v.iter().all(|p| p.get() == 0.0),
        }
    }
    /// A representative probability for tables: the common value, or the mean.
    pub fn summary(&self) -> f64 {
        match self {
            PerRobot::All(p) => p.get(),
            PerRobot::Each(v) if v.is_empty() => 0.0,
            PerRobot::Each(v) => v.iter().map(|p| p.get()).sum::<f64>() / v.len() as f64,
        }
    }
}

impl Serialize for PerRobot {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            PerRobot::All(p) => p.serialize(s),
            PerRobot::Each(v) => v.serialize(s),
        }
    }
}

struct PerRobotVisitor;
impl<'de> Visitor<'de> for PerRobotVisitor {
    type Value = PerRobot;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a probability in [0, 1], or a list with one probability per robot")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<PerRobot, E> {
        ProbabilityVisitor.visit_f64(v).map(PerRobot::All)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<PerRobot, E> {
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<PerRobot, E> {
        self.visit_f64(v as f64)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<PerRobot, A::Error> {
        let mut v = Vec::new();
        while let Some(p) = seq.next_element::<Probability>()? {
            v.push(p);
        }
        if v.is_empty() {
            return Err(de::Error::custom(
                "the list of per-robot probabilities is empty",
            ));
        }
        Ok(PerRobot::Each(v))
    }
}

impl<'de> Deserialize<'de> for PerRobot {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(PerRobotVisitor)
    }
}

/// In-execution failures: independent per-step probabilities, or a schedule.
#[derive(Debug, Clone, PartialEq)]
pub enum InExecution {
    /// Every functioning robot fails at every step with its probability.
    PerStep(PerRobot),
    /// At each listed step one functioning robot, chosen uniformly, fails
    /// (the authors' code's reading, semantics.md "Scheduled failures").
    Schedule(Vec<u32>),
}

impl Default for InExecution {
    fn default() -> Self {
        InExecution::PerStep(PerRobot::default())
    }
}

impl Serialize for InExecution {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            InExecution::PerStep(p) => p.serialize(s),
            InExecution::Schedule(steps) => crate::tagged::single_entry(s, "schedule", steps),
        }
    }
}

struct InExecutionVisitor;
impl<'de> Visitor<'de> for InExecutionVisitor {
    type Value = InExecution;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a probability, a list with one probability per robot, or {schedule: [steps]}")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<InExecution, E> {
        PerRobotVisitor.visit_f64(v).map(InExecution::PerStep)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<InExecution, E> {
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<InExecution, E> {
        self.visit_f64(v as f64)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<InExecution, A::Error> {
        PerRobotVisitor.visit_seq(seq).map(InExecution::PerStep)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<InExecution, A::Error> {
        let key: String = map
            .next_key()?
            .ok_or_else(|| de::Error::custom("expected {schedule: [steps]}, found an empty map"))?;
        if key != "schedule" {
            return Err(de::Error::unknown_field(&key, &["schedule"]));
        }
        let steps: Vec<u32> = map.next_value()?;
        if map.next_key::<String>()?.is_some() {
            return Err(de::Error::custom("in_execution map takes only `schedule`"));
        }
        if steps.contains(&0) {
            return Err(de::Error::custom(
                "schedule steps start at 1 (step 0 is deployment; use `predeployment`)",
            ));
        }
        if steps.windows(2).any(|w| w[0] >= w[1]) {
            return Err(de::Error::custom(
                "schedule steps must be strictly increasing",
            ));
        }
        Ok(InExecution::Schedule(steps))
    }
}

impl<'de> Deserialize<'de> for InExecution {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(InExecutionVisitor)
    }
}

/// The horizon `t_max`: a number of steps, or a multiple of the node count (`2n`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Horizon {
    /// Exactly this many steps.
    Steps(u32),
    /// `k * n` steps for a graph of `n` nodes (`2n` is the paper's protocol).
    TimesNodes(u32),
}

impl Default for Horizon {
    fn default() -> Self {
        Horizon::TimesNodes(2)
    }
}

/// The longest horizon accepted (a guard against typos such as `14000000`).
pub const MAX_HORIZON: u64 = 1_000_000;

impl Horizon {
    /// `t_max` for a graph of `n` nodes.
    pub fn resolve(self, n: usize) -> Result<u32, String> {
        let t = match self {
            Horizon::Steps(t) => t as u64,
            Horizon::TimesNodes(k) => k as u64 * n as u64,
        };
        if t == 0 || t > MAX_HORIZON {
            return Err(format!(
                "horizon {self} gives t_max = {t}; it must be in 1..={MAX_HORIZON}"
            ));
        }
        Ok(t as u32)
    }
}

impl fmt::Display for Horizon {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Horizon::Steps(t) => write!(f, "{t}"),
            Horizon::TimesNodes(1) => f.write_str("n"),
            Horizon::TimesNodes(k) => write!(f, "{k}n"),
        }
    }
}

impl FromStr for Horizon {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        let bad =
            || format!("expected a number of steps or a multiple of n such as `2n`, found `{s}`");
        if let Some(k) = s.strip_suffix('n') {
            let k = if k.is_empty() {
                1
            } else {
                k.trim().parse().map_err(|_| bad())?
            };
            if k == 0 {
                return Err(bad());
            }
            Ok(Horizon::TimesNodes(k))
        } else {
            match s.parse::<u32>() {
                Ok(0) | Err(_) => Err(bad()),
                Ok(t) => Ok(Horizon::Steps(t)),
            }
        }
    }
}

impl Serialize for Horizon {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Horizon::Steps(t) => s.serialize_u32(*t),
            other => s.serialize_str(&other.to_string()),
        }
    }
}

struct HorizonVisitor;
impl Visitor<'_> for HorizonVisitor {
    type Value = Horizon;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a positive number of steps or a multiple of n such as `2n`")
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Horizon, E> {
        if v == 0 || v > MAX_HORIZON {
            return Err(E::custom(format!(
                "horizon must be in 1..={MAX_HORIZON}, got {v}"
            )));
        }
        Ok(Horizon::Steps(v as u32))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Horizon, E> {
        if v <= 0 {
            return Err(E::custom(format!("horizon must be positive, got {v}")));
        }
        self.visit_u64(v as u64)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Horizon, E> {
        v.parse().map_err(E::custom)
    }
}

impl<'de> Deserialize<'de> for Horizon {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(HorizonVisitor)
    }
}

/// Deserializes an integer in `min..=max`, naming the bounds on failure.
pub fn bounded<'de, D: Deserializer<'de>>(
    d: D,
    what: &str,
    min: u64,
    max: u64,
) -> Result<u64, D::Error> {
    let v = u64::deserialize(d)?;
    if v < min || v > max {
        return Err(de::Error::custom(format!(
            "{what} must be in {min}..={max}, got {v}"
        )));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probabilities_outside_the_unit_interval_are_rejected() {
        assert!(serde_yaml::from_str::<Probability>("0.3").is_ok());
        assert!(serde_yaml::from_str::<Probability>("1").is_ok());
        for bad in ["1.5", "-0.1", ".nan", ".inf", "'x'"] {
            assert!(serde_yaml::from_str::<Probability>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn per_robot_lists_must_match_the_team() {
        let p: PerRobot = serde_yaml::from_str("[0.1, 0.2]").unwrap();
        assert_eq!(p.for_robots(2).unwrap(), vec![0.1, 0.2]);
        assert!(p.for_robots(3).is_err());
        let p: PerRobot = serde_yaml::from_str("0.25").unwrap();
        assert_eq!(p.for_robots(3).unwrap(), vec![0.25; 3]);
        assert!(serde_yaml::from_str::<PerRobot>("[]").is_err());
    }

    #[test]
    fn schedules_are_positive_and_increasing() {
        let s: InExecution = serde_yaml::from_str("{schedule: [8, 21]}").unwrap();
        assert_eq!(s, InExecution::Schedule(vec![8, 21]));
        assert!(serde_yaml::from_str::<InExecution>("{schedule: [21, 8]}").is_err());
        assert!(serde_yaml::from_str::<InExecution>("{schedule: [0]}").is_err());
        assert!(serde_yaml::from_str::<InExecution>("{schedul: [1]}").is_err());
    }

    #[test]
    fn horizons_round_trip() {
        for s in ["2n", "n", "140", "3n"] {
            let h: Horizon = s.parse().unwrap();
            assert_eq!(h.to_string(), s);
            let y = serde_yaml::to_string(&h).unwrap();
            assert_eq!(serde_yaml::from_str::<Horizon>(&y).unwrap(), h);
        }
        assert_eq!(Horizon::default().resolve(70).unwrap(), 140);
        for bad in ["0", "-3", "2m", "0n", "x"] {
            assert!(serde_yaml::from_str::<Horizon>(bad).is_err(), "{bad}");
        }
    }
}
