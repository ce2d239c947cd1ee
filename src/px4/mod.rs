//! PX4 itself, over MAVLink (feature `px4`): the offboard bridge that flies a
//! PX4 vehicle with the RTI tick, our plant as PX4 SITL's simulator, and both
//! together in lockstep (`lolnmpc px4-fly`), and the bridge in real time on a
//! real link (`lolnmpc px4-offboard`).
//!
//! MAVLink comes from the `mavlink` crate (rust-mavlink, `common` dialect);
//! [`messages`] is the only file that builds or reads a message and
//! [`frames`] the only one that converts PX4's NED / FRD to the models'
//! ENU / FLU.

pub mod airframe;
pub mod config;
pub mod cosim;
pub mod frames;
pub mod geodesy;
pub mod launcher;
pub mod link;
pub mod messages;
pub mod offboard;
pub mod px4_state;
pub mod realtime;
pub mod recording;
pub mod sim_endpoint;
pub mod sitl_plant;

pub use config::SitlConfig;
pub use cosim::{fly_px4, Px4Flight, Px4Links};
pub use launcher::Px4Process;
pub use link::Link;
pub use offboard::{Incoming, OffboardBridge, Outgoing, Phase};
pub use px4_state::{Odometry, Px4State};
pub use sim_endpoint::SimEndpoint;
pub use sitl_plant::SitlPlant;
