//! The settled state on disk, so that a second run on the same slope — the next
//! `validate-nanping`, another rain — skips the settle.
//!
//! A [`SettleCache`] (the settled world, the initial θ, the settle's outcome and notes,
//! and the factor of safety of the settled state when one was assessed) is written to
//! `DIR/<hash>.settle`, the hash (FNV-1a, 64 bit) taken over its key:
//!
//! - everything the settled state depends on (`settle_key`: terrain, particles,
//!   mechanics, soil, friction law, initial water, sensors, the settle's numerics);
//! - the program that wrote it (its path, size and modification time): a rebuilt or
//!   reinstalled raindem settles afresh, so a change to the physics never reads an old
//!   state;
//! - the layout's version.
//!
//! The key is stored in the file and compared whole on reading. The world is rebuilt
//! from the scenario (terrain, fill, walls) and the saved state read into it (dem-core
//! `World::restore_state`), which continues bit for bit where the settle ended: a run
//! from the cache gives the same numbers as a run that settled.
//!
//! A folder keeps the [`KEPT_STATES`] most recently written states; writing a new one
//! removes the older ones.
//!
//! Reading never fails a run: a missing file, another key, or a damaged or truncated
//! file is a [`CacheLoad::Miss`] that says why, and the run settles afresh. Writing
//! goes through a temporary file renamed into place, so a killed run leaves no half
//! file. f64 values are stored as their bits (little-endian).

use crate::coupling::{settle_key, SettleCache};
use crate::error::ScenarioError;
use crate::load::LoadedScenario;
use crate::world_build::build;
use dem_core::{RelaxOutcome, RelaxStop, UnbalancedForce, WorldState};
use std::path::{Path, PathBuf};

const MAGIC: &[u8] = b"raindem settled state\n";
const VERSION: u64 = 1;

/// What reading the cache found.
#[derive(Debug)]
pub enum CacheLoad {
    /// The settled state of this scenario, its world rebuilt and restored.
    Hit(Box<SettleCache>),
    /// No usable state; why, in words.
    Miss(String),
}

/// The key on disk: what the settle depends on, the program, the layout.
fn disk_key(l: &LoadedScenario) -> String {
    let exe = std::env::current_exe()
        .ok()
        .and_then(|p| {
            let m = std::fs::metadata(&p).ok()?;
            let t = m
                .modified()
                .ok()?
                .duration_since(std::time::UNIX_EPOCH)
                .ok()?;
            Some(format!("{} {} {}", p.display(), m.len(), t.as_nanos()))
        })
        .unwrap_or_else(|| "unknown program".into());
    format!("{}\nprogram {exe}\nlayout {VERSION}", settle_key(l))
}

/// FNV-1a over the bytes: a file name, not a check (the key is compared whole).
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The cache file of a scenario in `dir`.
pub fn cache_file(dir: &Path, l: &LoadedScenario) -> PathBuf {
    dir.join(format!("{:016x}.settle", fnv1a64(disk_key(l).as_bytes())))
}

fn put_u64(b: &mut Vec<u8>, n: u64) {
    b.extend_from_slice(&n.to_le_bytes());
}
fn put_str(b: &mut Vec<u8>, s: &str) {
    put_u64(b, s.len() as u64);
    b.extend_from_slice(s.as_bytes());
}
fn put_reals(b: &mut Vec<u8>, xs: &[f64]) {
    put_u64(b, xs.len() as u64);
    xs.iter().for_each(|x| put_u64(b, x.to_bits()));
}
fn put_ints(b: &mut Vec<u8>, ns: &[u64]) {
    put_u64(b, ns.len() as u64);
    ns.iter().for_each(|&n| put_u64(b, n));
}

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u64(&mut self) -> Result<u64, String> {
        if self.0.len() < 8 {
            return Err("the file ends early".into());
        }
        let (a, rest) = self.0.split_at(8);
        self.0 = rest;
        Ok(u64::from_le_bytes(a.try_into().expect("8 bytes")))
    }
    fn count(&mut self, item_bytes: usize) -> Result<usize, String> {
        let n = self.u64()?;
        if n.saturating_mul(item_bytes as u64) > self.0.len() as u64 {
            return Err(format!("a length of {n} runs past the end of the file"));
        }
        Ok(n as usize)
    }
    fn str(&mut self) -> Result<String, String> {
        let n = self.count(1)?;
        let (a, rest) = self.0.split_at(n);
        self.0 = rest;
        String::from_utf8(a.to_vec()).map_err(|_| "a text field is not UTF-8".into())
    }
    fn reals(&mut self) -> Result<Vec<f64>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.u64().map(f64::from_bits)).collect()
    }
    fn ints(&mut self) -> Result<Vec<u64>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.u64()).collect()
    }
}

fn ratio_reals(r: &UnbalancedForce) -> [f64; 4] {
    [
        r.mean_ratio,
        r.max_ratio,
        r.mean_unbalanced_n,
        r.mean_contact_force_n,
    ]
}

fn ratio_of(x: &[f64]) -> UnbalancedForce {
    UnbalancedForce {
        mean_ratio: x[0],
        max_ratio: x[1],
        mean_unbalanced_n: x[2],
        mean_contact_force_n: x[3],
    }
}

/// Writes `cache` (made from scenario `l`) to `path`, through a temporary file.
pub fn save(cache: &SettleCache, l: &LoadedScenario, path: &Path) -> Result<(), ScenarioError> {
    let mut b = Vec::new();
    b.extend_from_slice(MAGIC);
    put_u64(&mut b, VERSION);
    put_str(&mut b, &disk_key(l));
    put_str(
        &mut b,
        &serde_json::to_string(&cache.notes).expect("strings serialise"),
    );
    let stability = match &cache.start_stability {
        Some(s) => serde_json::to_string(s).expect("a stability record serialises"),
        None => String::new(),
    };
    put_str(&mut b, &stability);
    let s = &cache.settle;
    let mut reals = cache.theta0.clone();
    reals.extend(ratio_reals(&s.outcome.ratio));
    reals.extend(ratio_reals(&s.state.ratio));
    reals.extend(ratio_reals(&s.state.ratio_all));
    put_reals(&mut b, &reals);
    let mut ints = vec![
        (s.outcome.stop == RelaxStop::ReachedTarget) as u64,
        s.outcome.steps,
        s.state.loose as u64,
        s.state.loose_moving as u64,
        s.state.moving as u64,
    ];
    ints.extend(s.state.body.iter().map(|&i| i as u64));
    put_ints(&mut b, &ints);
    let w = cache.built.world.state();
    put_reals(&mut b, &w.reals);
    put_ints(&mut b, &w.ints);
    let io = |e: std::io::Error| ScenarioError::Io {
        file: l.file.clone(),
        field: "settled-state cache".into(),
        path: path.to_path_buf(),
        source: e,
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = path.with_extension("settle.tmp");
    std::fs::write(&tmp, &b).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)?;
    if let Some(dir) = path.parent() {
        prune(dir, KEPT_STATES);
    }
    Ok(())
}

/// How many settled states a cache folder keeps: each change to what the settle
/// depends on writes a new file (2.3 MB on the quick Nanping scene), and a user trying
/// variants would otherwise fill the folder without end.
pub const KEPT_STATES: usize = 8;

/// Removes all but the `keep` most recently written `.settle` files of `dir`. Best
/// effort: a file that cannot be read or removed stays, and nothing fails the run.
pub fn prune(dir: &Path, keep: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut states: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(|e| {
            let e = e.ok()?;
            let path = e.path();
            if path.extension()? != "settle" {
                return None;
            }
            Some((e.metadata().ok()?.modified().ok()?, path))
        })
        .collect();
    // Newest first; the name breaks ties, so the choice does not depend on the listing.
    states.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    for (_, path) in states.into_iter().skip(keep) {
        let _ = std::fs::remove_file(path);
    }
}

/// Reads the cache of scenario `l` at `path`. Errors of the scenario itself (its
/// terrain, say) are errors; anything wrong with the file is a miss that says why.
pub fn load(path: &Path, l: &LoadedScenario) -> Result<CacheLoad, ScenarioError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(CacheLoad::Miss(format!(
                "no settled state at {}",
                path.display()
            )))
        }
        Err(e) => {
            return Ok(CacheLoad::Miss(format!(
                "cannot read {}: {e}",
                path.display()
            )))
        }
    };
    let parsed = match parse(&bytes, &disk_key(l)) {
        Ok(p) => p,
        Err(why) => {
            return Ok(CacheLoad::Miss(format!(
                "{}: {why}; settling afresh",
                path.display()
            )))
        }
    };
    let mut built = build(l)?;
    if let Err(e) = built.world.restore_state(&parsed.world) {
        return Ok(CacheLoad::Miss(format!(
            "{}: {e}; settling afresh",
            path.display()
        )));
    }
    if let Some(i) = parsed
        .settle
        .state
        .body
        .iter()
        .find(|&&i| i >= built.world.len())
    {
        return Ok(CacheLoad::Miss(format!(
            "{}: body particle {i} of {}; settling afresh",
            path.display(),
            built.world.len()
        )));
    }
    if parsed.theta0.len() != built.world.len() {
        return Ok(CacheLoad::Miss(format!(
            "{}: {} water contents for {} particles; settling afresh",
            path.display(),
            parsed.theta0.len(),
            built.world.len()
        )));
    }
    Ok(CacheLoad::Hit(Box::new(SettleCache {
        key: settle_key(l),
        built,
        settle: parsed.settle,
        notes: parsed.notes,
        theta0: parsed.theta0,
        start_stability: parsed.start_stability,
    })))
}

struct Parsed {
    notes: Vec<String>,
    start_stability: Option<(String, crate::record::StabilityRecord)>,
    theta0: Vec<f64>,
    settle: crate::coupling::Relaxed,
    world: WorldState,
}

fn parse(bytes: &[u8], key: &str) -> Result<Parsed, String> {
    let rest = bytes
        .strip_prefix(MAGIC)
        .ok_or("not a raindem settled-state file")?;
    let mut b = Bytes(rest);
    let v = b.u64()?;
    if v != VERSION {
        return Err(format!("layout version {v}, this raindem reads {VERSION}"));
    }
    if b.str()? != key {
        return Err("written for other settling inputs or by another raindem build".into());
    }
    let notes: Vec<String> =
        serde_json::from_str(&b.str()?).map_err(|e| format!("its notes: {e}"))?;
    let stability = b.str()?;
    let start_stability = match stability.is_empty() {
        true => None,
        false => Some(
            serde_json::from_str(&stability).map_err(|e| format!("its stability record: {e}"))?,
        ),
    };
    let reals = b.reals()?;
    let ints = b.ints()?;
    let world = WorldState {
        reals: b.reals()?,
        ints: b.ints()?,
    };
    if !b.0.is_empty() {
        return Err("bytes left over after the last field".into());
    }
    if reals.len() < 12 || ints.len() < 5 {
        return Err("the settle's record is cut short".into());
    }
    let n = reals.len() - 12;
    let r = &reals[n..];
    let body = ints[5..]
        .iter()
        .map(|&i| usize::try_from(i).map_err(|_| "a body index out of range".to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let settle = crate::coupling::Relaxed {
        outcome: RelaxOutcome {
            stop: match ints[0] {
                1 => RelaxStop::ReachedTarget,
                _ => RelaxStop::StepBudget,
            },
            steps: ints[1],
            ratio: ratio_of(&r[0..4]),
        },
        state: crate::body::BodyState {
            body,
            loose: ints[2] as usize,
            loose_moving: ints[3] as usize,
            moving: ints[4] as usize,
            ratio: ratio_of(&r[4..8]),
            ratio_all: ratio_of(&r[8..12]),
        },
    };
    Ok(Parsed {
        notes,
        start_stability,
        theta0: reals[..n].to_vec(),
        settle,
        world,
    })
}

#[cfg(test)]
mod tests {
    use super::prune;
    use std::time::{Duration, SystemTime};

    #[test]
    fn a_folder_keeps_only_its_most_recent_states_and_whatever_else_it_holds() {
        let dir = std::env::temp_dir().join(format!("raindem-prune-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let t0 = SystemTime::UNIX_EPOCH + Duration::from_secs(1_700_000_000);
        // Written in the order 0..10, an hour apart, listed in another order.
        for k in [3, 7, 0, 9, 1, 5, 8, 2, 6, 4] {
            let path = dir.join(format!("{k:02}.settle"));
            std::fs::write(&path, b"x").unwrap();
            let f = std::fs::File::options().write(true).open(&path).unwrap();
            f.set_modified(t0 + Duration::from_secs(3600 * k)).unwrap();
        }
        std::fs::write(dir.join("notes.txt"), b"mine").unwrap();
        prune(&dir, 8);
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        let mut expected: Vec<String> = (2..10).map(|k| format!("{k:02}.settle")).collect();
        expected.push("notes.txt".into());
        assert_eq!(left, expected);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
