//! Starting a PX4 v1.13 SITL binary for one flight, the way its
//! `sitl_run.sh` does, in a fresh working folder: a copy of the build's
//! ROMFS (`<build>/etc`) with the vehicle file's airframe added
//! ([`super::airframe`]), `PX4_SIM_MODEL` naming it, the build's `bin` (PX4's
//! module commands) on the `PATH`, PX4's working directory beside it (fresh
//! parameters every run), no shell (`-d`), its console output in `px4.log`.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use crate::sim::VehicleConfig;

use super::airframe::{airframe_script, AIRFRAME_ID, AIRFRAME_NAME};

/// A running PX4, ended when dropped.
#[derive(Debug)]
pub struct Px4Process {
    child: Child,
    log: PathBuf,
}

impl Px4Process {
    /// Starts `px4_bin` (`<build>/bin/px4` of `make px4_sitl_default`) for
    /// `vehicle` in `workdir` (created; its previous contents are replaced).
    pub fn start(px4_bin: &Path, vehicle: &VehicleConfig, workdir: &Path) -> Result<Self, String> {
        let build = sitl_build(px4_bin)?;
        let romfs = build.join("etc");
        if workdir.exists() {
            std::fs::remove_dir_all(workdir).map_err(|e| format!("{}: {e}", workdir.display()))?;
        }
        let etc = workdir.join("etc");
        copy_dir(&romfs, &etc)?;
        let airframe = etc.join("init.d-posix/airframes").join(format!("{AIRFRAME_ID}_{AIRFRAME_NAME}"));
        std::fs::write(&airframe, airframe_script(vehicle)?).map_err(|e| format!("{}: {e}", airframe.display()))?;
        let rootfs = workdir.join("rootfs");
        std::fs::create_dir_all(&rootfs).map_err(|e| format!("{}: {e}", rootfs.display()))?;
        let log = workdir.join("px4.log");
        let out = std::fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
        let err = out.try_clone().map_err(|e| format!("{}: {e}", log.display()))?;
        let bin = build.join("bin");
        let path = std::env::var_os("PATH").map_or(bin.clone().into_os_string(), |p| {
            let mut joined = bin.clone().into_os_string();
            joined.push(":");
            joined.push(p);
            joined
        });
        let child = Command::new(px4_bin)
            .arg("-d")
            .arg(&etc)
            .args(["-s", "etc/init.d-posix/rcS"])
            .current_dir(&rootfs)
            .env("PX4_SIM_MODEL", AIRFRAME_NAME)
            .env("PATH", path)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .map_err(|e| format!("--px4-bin {}: {e}", px4_bin.display()))?;
        Ok(Self { child, log })
    }

    /// PX4's console output so far.
    pub fn log_path(&self) -> &Path {
        &self.log
    }

    /// Whether PX4 has exited, with its status.
    pub fn exited(&mut self) -> Option<String> {
        self.child.try_wait().ok().flatten().map(|status| status.to_string())
    }
}

/// The build folder of `px4_bin` (`<build>/bin/px4`), checked to hold a PX4
/// SITL build: the binary and the ROMFS start script beside it.
pub fn sitl_build(px4_bin: &Path) -> Result<&Path, String> {
    let build = px4_bin.parent().and_then(Path::parent).ok_or_else(|| format!("--px4-bin {}: expected <build>/bin/px4", px4_bin.display()))?;
    let rcs = build.join("etc/init.d-posix/rcS");
    if !px4_bin.is_file() || !rcs.is_file() {
        return Err(format!("--px4-bin {}: not a PX4 SITL build (expected the binary and {} beside it)", px4_bin.display(), rcs.display()));
    }
    Ok(build)
}

impl Drop for Px4Process {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn copy_dir(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
    for entry in std::fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))? {
        let entry = entry.map_err(|e| format!("{}: {e}", from.display()))?;
        let target = to.join(entry.file_name());
        let kind = entry.file_type().map_err(|e| format!("{}: {e}", entry.path().display()))?;
        if kind.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target).map_err(|e| format!("{}: {e}", entry.path().display()))?;
        }
    }
    Ok(())
}
