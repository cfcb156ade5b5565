//! A real Slurm run: bring up a single-node cluster (`farm/slurm_test_cluster.sh`),
//! submit the documented array job (`farm/slurm_render.sh`, the file `docs/farm.md`
//! quotes) for a 12-frame range in chunks of 3, wait for it, compare every frame with a
//! local `impasto render` of the same range, and tear the cluster down.
//!
//! Needs Debian's `slurm-wlm` and `munge` packages and root. Without them the test is
//! skipped with a note, except under `CI=true`, where it fails.

mod farm_support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use farm_support::*;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Why Slurm cannot run here, if it cannot.
fn missing_prerequisite() -> Option<String> {
    for bin in ["munged", "slurmctld", "slurmd"] {
        if !Path::new("/usr/sbin").join(bin).exists() {
            return Some(format!(
                "/usr/sbin/{bin} is missing (apt-get install slurm-wlm munge)"
            ));
        }
    }
    for bin in ["sbatch", "squeue", "sinfo"] {
        if Command::new(bin).arg("--version").output().is_err() {
            return Some(format!(
                "`{bin}` is not on the PATH (apt-get install slurm-wlm)"
            ));
        }
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| o.stdout)
        .unwrap_or_default();
    if uid.trim_ascii() != b"0" {
        return Some("the single-node test cluster must be started as root".into());
    }
    None
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// The running test cluster; dropping it tears it down, even when the test fails.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Cluster {
    fn up(dir: &Path) -> Cluster {
        let out = Command::new(repo("farm/slurm_test_cluster.sh"))
            .arg("up")
            .arg(dir)
            .env("SLURMCTLD_PORT", free_port().to_string())
            .env("SLURMD_PORT", free_port().to_string())
            .output()
            .unwrap();
        let cluster = Cluster {
            dir: dir.to_path_buf(),
            conf: dir.join("slurm.conf"),
        };
        assert!(
            out.status.success(),
            "cluster did not start: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        cluster
    }

    fn cmd(&self, bin: &str) -> Command {
        let mut c = Command::new(bin);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn daemon_pids(&self) -> Vec<u32> {
        ["munged", "slurmctld", "slurmd"]
            .iter()
            .filter_map(|d| std::fs::read_to_string(self.dir.join(format!("{d}.pid"))).ok())
            .filter_map(|s| s.trim().parse().ok())
            .collect()
    }

    fn logs(&self) -> String {
        ["slurmctld.log", "slurmd.log"]
            .iter()
            .map(|l| {
                let text = std::fs::read_to_string(self.dir.join(l)).unwrap_or_default();
                let tail: Vec<&str> = text.lines().rev().take(15).collect();
                format!(
                    "--- {l}\n{}",
                    tail.into_iter().rev().collect::<Vec<_>>().join("\n")
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(repo("farm/slurm_test_cluster.sh"))
            .arg("down")
            .arg(&self.dir)
            .status();
    }
}

#[test]
fn slurm_array_job_renders_the_same_frames_as_a_local_render() {
    if let Some(why) = missing_prerequisite() {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("Slurm test cannot run and CI=true: {why}");
        }
        eprintln!("note: skipping the Slurm test: {why}");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), 160, 120, 60.0);
    let scene = scene.to_str().unwrap();
    let local = dir.path().join("local");
    render_ok(&[
        "render",
        scene,
        "--frames",
        "1-12",
        "--out",
        &pattern(&local),
        "-q",
    ]);

    let cluster = Cluster::up(&dir.path().join("cluster"));
    let work = dir.path().join("work");
    let farm_out = dir.path().join("farm");
    std::fs::create_dir_all(&work).unwrap();
    let submitted = cluster
        .cmd("sbatch")
        .args(["--parsable", "--array=1-12:3", "--chdir"])
        .arg(&work)
        .arg(repo("farm/slurm_render.sh"))
        .args([scene, "12", "--out", &pattern(&farm_out)])
        .env("IMPASTO", env!("CARGO_BIN_EXE_impasto"))
        .output()
        .unwrap();
    assert!(
        submitted.status.success(),
        "sbatch failed: {}\n{}",
        String::from_utf8_lossy(&submitted.stderr),
        cluster.logs()
    );
    let job = String::from_utf8_lossy(&submitted.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap()
        .to_string();
    assert!(job.parse::<u64>().is_ok(), "unexpected job id `{job}`");

    let deadline = Instant::now() + Duration::from_secs(180);
    loop {
        let q = cluster
            .cmd("squeue")
            .args(["-h", "-j", &job])
            .output()
            .unwrap();
        assert!(
            q.status.success(),
            "squeue failed: {}",
            String::from_utf8_lossy(&q.stderr)
        );
        if q.stdout.iter().all(u8::is_ascii_whitespace) {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "job {job} still queued after 180 s:\n{}\n{}",
            String::from_utf8_lossy(&q.stdout),
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(250));
    }

    // One log per chunk, each naming its frames.
    let chunks: Vec<String> = (1..=12)
        .step_by(3)
        .map(|f| {
            let log = work.join(format!("impasto-{job}_{f}.log"));
            let text = std::fs::read_to_string(&log)
                .unwrap_or_else(|e| panic!("{}: {e}\n{}", log.display(), cluster.logs()));
            text.lines().next().unwrap_or_default().to_string()
        })
        .collect();
    for (c, f) in chunks.iter().zip([1, 4, 7, 10]) {
        let want = format!("task {job}_{f}: frames {f}-{}", f + 2);
        assert!(c.starts_with(&want), "`{c}` should start with `{want}`");
    }

    let want = files(&local);
    let got = files(&farm_out);
    assert_eq!(want.len(), 12);
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        want.keys().collect::<Vec<_>>(),
        "the farm wrote other files than the local render"
    );
    for (name, bytes) in &want {
        assert!(got[name] == *bytes, "{name} differs from the local render");
    }

    let pids = cluster.daemon_pids();
    assert_eq!(pids.len(), 3, "pid files of munged, slurmctld, slurmd");
    drop(cluster);
    for pid in pids {
        assert!(
            !Path::new(&format!("/proc/{pid}")).exists(),
            "daemon {pid} still running after teardown"
        );
    }
}
