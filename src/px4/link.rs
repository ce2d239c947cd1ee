//! A MAVLink link over the `mavlink` crate's transports (`udpin:`,
//! `udpout:`, `tcpout:`, `serial:<port>:<baud>`) or, for `tcpin:` (PX4's
//! simulator link), a TCP listener of ours with Nagle's algorithm off: a
//! lockstep exchange is one small message each way per 4 ms, which Nagle's
//! algorithm and delayed acknowledgements would hold back by tens of
//! milliseconds each. A reader thread feeds a channel, so the caller can wait
//! with a timeout or poll. Messages are encoded and decoded by the crate.

use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use mavlink::dialects::common::MavMessage;
use mavlink::{MavConnection, MavHeader, MavlinkReader};

/// Our MAVLink system id (an onboard computer beside the autopilot, system 1).
pub const OUR_SYSTEM_ID: u8 = 1;
/// Our component id (MAV_COMP_ID_ONBOARD_COMPUTER).
pub const OUR_COMPONENT_ID: u8 = 191;

/// The transport under a link.
enum Transport {
    /// One of the crate's.
    Crate(Arc<mavlink::Connection<MavMessage>>),
    /// Our TCP server end, no delay.
    Tcp(TcpStream, Vec<u8>),
}

/// One open link.
pub struct Link {
    address: String,
    transport: Transport,
    incoming: Receiver<Result<(MavHeader, MavMessage), String>>,
    sequence: u8,
}

impl std::fmt::Debug for Link {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Link({})", self.address)
    }
}

impl Link {
    /// Opens `address` (blocks for `tcpin:` until the peer connects).
    pub fn open(address: &str) -> Result<Self, String> {
        if let Some(listen) = address.strip_prefix("tcpin:") {
            return Self::tcp_server(address, listen);
        }
        let mut connection = mavlink::connect::<MavMessage>(address).map_err(|e| format!("{address}: {e}"))?;
        connection.set_protocol_version(mavlink::MavlinkVersion::V2);
        connection.set_allow_recv_any_version(true);
        let connection = Arc::new(connection);
        let (sender, incoming) = mpsc::channel();
        let reader = Arc::clone(&connection);
        let name = address.to_string();
        std::thread::Builder::new()
            .name(format!("mavlink {address}"))
            .spawn(move || loop {
                let received = reader.recv();
                let fatal = matches!(&received, Err(mavlink::error::MessageReadError::Io(e)) if e.kind() != std::io::ErrorKind::WouldBlock && e.kind() != std::io::ErrorKind::TimedOut);
                let item = received.map_err(|e| format!("{name}: {e}"));
                let parse_error = item.is_err() && !fatal;
                if parse_error {
                    continue;
                }
                if sender.send(item).is_err() || fatal {
                    return;
                }
            })
            .map_err(|e| format!("{address}: starting the reader thread: {e}"))?;
        Ok(Self { address: address.to_string(), transport: Transport::Crate(connection), incoming, sequence: 0 })
    }

    /// Accepts one connection on `listen` (`host:port`).
    fn tcp_server(address: &str, listen: &str) -> Result<Self, String> {
        let listener = TcpListener::bind(listen).map_err(|e| format!("{address}: {e}"))?;
        let (stream, _) = listener.accept().map_err(|e| format!("{address}: {e}"))?;
        stream.set_nodelay(true).map_err(|e| format!("{address}: {e}"))?;
        let reading = stream.try_clone().map_err(|e| format!("{address}: {e}"))?;
        let (sender, incoming) = mpsc::channel();
        let name = address.to_string();
        std::thread::Builder::new()
            .name(format!("mavlink {address}"))
            .spawn(move || {
                let mut reader = MavlinkReader::new(reading);
                loop {
                    match reader.read_any_message::<MavMessage>() {
                        Ok(item) => {
                            if sender.send(Ok(item)).is_err() {
                                return;
                            }
                        }
                        Err(mavlink::error::MessageReadError::Io(e)) => {
                            let _ = sender.send(Err(format!("{name}: {e}")));
                            return;
                        }
                        Err(_) => continue,
                    }
                }
            })
            .map_err(|e| format!("{address}: starting the reader thread: {e}"))?;
        Ok(Self { address: address.to_string(), transport: Transport::Tcp(stream, Vec::with_capacity(300)), incoming, sequence: 0 })
    }

    /// Sends `message` as our system and component; returns the header used.
    pub fn send(&mut self, message: &MavMessage) -> Result<MavHeader, String> {
        let header = MavHeader { system_id: OUR_SYSTEM_ID.into(), component_id: OUR_COMPONENT_ID, sequence: self.sequence };
        self.sequence = self.sequence.wrapping_add(1);
        let failed = |e: String| format!("{}: sending {}: {e}", self.address, super::messages::name(message));
        match &mut self.transport {
            Transport::Crate(connection) => {
                connection.send(&header, message).map_err(|e| failed(e.to_string()))?;
            }
            Transport::Tcp(stream, frame) => {
                frame.clear();
                mavlink::write_v2_msg(frame, header, message).map_err(|e| failed(e.to_string()))?;
                stream.write_all(frame).map_err(|e| failed(e.to_string()))?;
            }
        }
        Ok(header)
    }

    /// The next message, waiting up to `timeout`; `Ok(None)` when none came,
    /// `Err` when the link closed.
    pub fn recv_timeout(&self, timeout: Duration) -> Result<Option<(MavHeader, MavMessage)>, String> {
        match self.incoming.recv_timeout(timeout) {
            Ok(item) => item.map(Some),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(format!("{}: the link closed", self.address)),
        }
    }

    /// The next message already received, if any.
    pub fn poll(&self) -> Result<Option<(MavHeader, MavMessage)>, String> {
        self.recv_timeout(Duration::ZERO)
    }

    /// The address it was opened with.
    pub fn address(&self) -> &str {
        &self.address
    }
}
