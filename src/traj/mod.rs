//! traj (work in progress).
