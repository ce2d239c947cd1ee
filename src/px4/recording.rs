//! Recorded MAVLink traffic: every message a link carried, with its time and
//! direction, as MAVLink 2 frames (the `mavlink` crate's own encoding), so a
//! run against real PX4 can be replayed in tests without PX4.
//!
//! File format, per record, little-endian: `u64` time (us, the plant's clock
//! in lockstep), `u8` link ([`Channel`]), `u8` direction (0 from PX4, 1 to
//! PX4), `u16` frame length, the frame.

use std::io::{Read, Write};
use std::path::Path;

use mavlink::dialects::common::MavMessage;
use mavlink::{MavHeader, MavlinkReader};

/// Which link a record was on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// The simulator link (TCP 4560).
    Simulator = 0,
    /// The offboard link (UDP 14540).
    Offboard = 1,
}

/// One recorded message.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Time (us).
    pub time_us: u64,
    /// The link.
    pub channel: Channel,
    /// Whether PX4 sent it.
    pub from_px4: bool,
    /// Its header.
    pub header: MavHeader,
    /// The message.
    pub message: MavMessage,
}

/// Appends records to a writer.
#[derive(Debug)]
pub struct Recorder<W: Write> {
    out: W,
    frame: Vec<u8>,
}

impl<W: Write> Recorder<W> {
    /// A recorder writing to `out`.
    pub fn new(out: W) -> Self {
        Self { out, frame: Vec::with_capacity(300) }
    }

    /// Writes one record.
    pub fn record(&mut self, time_us: u64, channel: Channel, from_px4: bool, header: &MavHeader, message: &MavMessage) -> Result<(), String> {
        self.frame.clear();
        mavlink::write_v2_msg(&mut self.frame, *header, message).map_err(|e| format!("encoding {}: {e}", super::messages::name(message)))?;
        let length = u16::try_from(self.frame.len()).map_err(|_| "a MAVLink frame over 65535 bytes".to_string())?;
        let mut head = [0u8; 12];
        head[..8].copy_from_slice(&time_us.to_le_bytes());
        head[8] = channel as u8;
        head[9] = u8::from(!from_px4);
        head[10..].copy_from_slice(&length.to_le_bytes());
        self.out.write_all(&head).and_then(|()| self.out.write_all(&self.frame)).map_err(|e| format!("writing the recording: {e}"))
    }

    /// Flushes the writer.
    pub fn flush(&mut self) -> Result<(), String> {
        self.out.flush().map_err(|e| format!("writing the recording: {e}"))
    }
}

/// Reads every record of a recording file; errors name the file and the byte offset.
pub fn read_recording(path: &Path) -> Result<Vec<Record>, String> {
    let mut bytes = Vec::new();
    std::fs::File::open(path).and_then(|mut f| f.read_to_end(&mut bytes)).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_recording(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses a recording's bytes.
pub fn parse_recording(bytes: &[u8]) -> Result<Vec<Record>, String> {
    let mut records = Vec::new();
    let mut at = 0;
    while at < bytes.len() {
        let head = bytes.get(at..at + 12).ok_or_else(|| format!("byte {at}: a record header cut short ({} bytes left, expected 12)", bytes.len() - at))?;
        let time_us = u64::from_le_bytes(head[..8].try_into().unwrap_or_default());
        let channel = match head[8] {
            0 => Channel::Simulator,
            1 => Channel::Offboard,
            other => return Err(format!("byte {}: link {other}, expected 0 (simulator) or 1 (offboard)", at + 8)),
        };
        let from_px4 = match head[9] {
            0 => true,
            1 => false,
            other => return Err(format!("byte {}: direction {other}, expected 0 (from PX4) or 1 (to PX4)", at + 9)),
        };
        let length = usize::from(u16::from_le_bytes([head[10], head[11]]));
        let frame = bytes.get(at + 12..at + 12 + length).ok_or_else(|| format!("byte {at}: a {length}-byte frame cut short"))?;
        let (header, message) = MavlinkReader::new(frame)
            .read_any_message::<MavMessage>()
            .map_err(|e| format!("byte {at}: not a MAVLink frame of the common dialect: {e}"))?;
        records.push(Record { time_us, channel, from_px4, header, message });
        at += 12 + length;
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::HEARTBEAT_DATA;

    #[test]
    fn records_round_trip_and_damage_is_located() {
        let mut bytes = Vec::new();
        let header = MavHeader { system_id: 1, component_id: 1, sequence: 7 };
        let message = MavMessage::HEARTBEAT(HEARTBEAT_DATA::default());
        let mut recorder = Recorder::new(&mut bytes);
        recorder.record(42, Channel::Offboard, true, &header, &message).unwrap();
        recorder.record(43, Channel::Simulator, false, &header, &message).unwrap();
        let records = parse_recording(&bytes).unwrap();
        assert_eq!(records.len(), 2);
        assert_eq!((records[0].time_us, records[0].channel, records[0].from_px4), (42, Channel::Offboard, true));
        assert_eq!(records[1].message, message);
        assert_eq!(records[1].header.sequence, 7);
        let error = parse_recording(&bytes[..bytes.len() - 3]).unwrap_err();
        assert!(error.contains("cut short"), "{error}");
        let mut bad = bytes.clone();
        bad[8] = 9;
        assert!(parse_recording(&bad).unwrap_err().starts_with("byte 8: link 9"));
    }
}
