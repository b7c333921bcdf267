//! `--rerun`: the Rerun observer in builds with the `rerun` cargo feature (the default); in
//! builds without it (`--no-default-features`, as the benchmarks use) the option is refused
//! with exit code 2 before anything runs.

#[cfg(feature = "rerun")]
mod imp {
    use crate::Failure;
    use std::path::PathBuf;
    use swarmseg_rerun::{RerunObserver, RerunOptions, RerunTarget};
    pub use swarmseg_rerun::{RerunObserver as Recorder, RerunTarget as Target};
    use swarmseg_sim::Scene;

    /// Parses the words after `--rerun`.
    pub fn parse(words: &[String]) -> Result<Target, Failure> {
        let bad = |m: String| Failure {
            code: 2,
            error: anyhow::anyhow!("--rerun: {m}"),
        };
        match words {
            [mode, file] if mode == "save" => {
                let path = PathBuf::from(file);
                if !swarmseg_rerun::is_rrd(&path) {
                    return Err(bad(format!("the file should end in .rrd, got {file:?}")));
                }
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    if !dir.is_dir() {
                        return Err(bad(format!("directory {} does not exist", dir.display())));
                    }
                }
                Ok(RerunTarget::Save(path))
            }
            [mode] if mode == "save" => Err(bad(
                "`save` needs a file name, e.g. --rerun save run.rrd".into(),
            )),
            [mode] if mode == "spawn" => Ok(RerunTarget::Spawn),
            [mode] if mode == "connect" => Ok(RerunTarget::Connect(None)),
            [mode, url] if mode == "connect" => Ok(RerunTarget::Connect(Some(url.clone()))),
            _ => Err(bad(format!(
                "expected `save FILE.rrd`, `spawn` or `connect [URL]`, got {:?}",
                words.join(" ")
            ))),
        }
    }

    /// Opens the recording.
    pub fn open(
        target: &Target,
        scene: &Scene,
        log_every: Option<u64>,
        links: bool,
        labels: bool,
    ) -> Result<Recorder, Failure> {
        let mut options = RerunOptions::default_for(scene.steps());
        options.log_every = log_every.unwrap_or(options.log_every);
        options.links = links;
        options.labels = labels;
        RerunObserver::open(target, scene, options).map_err(|e| Failure {
            // Too many groups is the scene's fault (bad input); a sink that fails is not.
            code: if matches!(e, swarmseg_rerun::RerunError::TooManyGroups(_)) {
                2
            } else {
                1
            },
            error: anyhow::Error::new(e),
        })
    }

    /// Closes a recording whose run failed; a saved file is removed (nothing half-written).
    pub fn discard(recorder: Option<Recorder>, target: Option<&Target>) {
        drop(recorder);
        if let Some(RerunTarget::Save(path)) = target {
            let _ = std::fs::remove_file(path);
        }
    }
}

#[cfg(not(feature = "rerun"))]
mod imp {
    use crate::Failure;
    use swarmseg_sim::observer::ObserverError;
    use swarmseg_sim::{Frame, Observer, Scene};

    /// No target exists in a build without Rerun.
    pub enum Target {}
    /// No recorder exists in a build without Rerun.
    pub enum Recorder {}

    impl<const D: usize> Observer<D> for Recorder {
        fn step(&mut self, _: &Frame<'_, D>) -> Result<(), ObserverError> {
            match *self {}
        }
    }

    pub fn parse(_: &[String]) -> Result<Target, Failure> {
        Err(Failure {
            code: 2,
            error: anyhow::anyhow!(
                "--rerun: this swarmseg was built without Rerun support \
                 (rebuild with the default features, or `--features rerun`)"
            ),
        })
    }

    pub fn open(
        target: &Target,
        _: &Scene,
        _: Option<u64>,
        _: bool,
        _: bool,
    ) -> Result<Recorder, Failure> {
        match *target {}
    }

    pub fn discard(_: Option<Recorder>, _: Option<&Target>) {}
}

/// `parse` turns the words after `--rerun` into a target (exit 2 on bad words, or in a build
/// without Rerun); `open` opens the recording of a scene; `discard` closes the recording of a
/// failed run, removing a saved file.
pub use imp::{discard, open, parse, Recorder};

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "rerun")]
    #[test]
    fn words_after_rerun() {
        assert!(parse(&["spawn".into()]).is_ok());
        assert!(parse(&["save".into(), "run.rrd".into()]).is_ok());
        assert_eq!(
            parse(&["save".into(), "run.txt".into()])
                .err()
                .map(|f| f.code),
            Some(2)
        );
        assert_eq!(parse(&["fly".into()]).err().map(|f| f.code), Some(2));
    }

    #[cfg(not(feature = "rerun"))]
    #[test]
    fn a_build_without_rerun_refuses_the_option() {
        let f = parse(&["spawn".into()]).err().expect("refused");
        assert_eq!(f.code, 2);
        assert!(f.error.to_string().contains("without Rerun support"));
    }
}
