//! The serial transport: Bluetooth SPP (`/dev/rfcomm*`, a COM port), USB serial, or a
//! pseudo-terminal (the simulated robot of `acotc sim-robot`). Built on `serialport` without
//! libudev.

use std::io::{ErrorKind, Read, Write};
use std::time::Duration;

use super::link::{LinkError, Transport};

/// The eb500's default baud rate (8N1).
pub const DEFAULT_BAUD: u32 = 9600;

/// A serial port found on this machine.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PortInfo {
    /// Its path (`/dev/ttyUSB0`, `/dev/rfcomm0`, `COM3`).
    pub path: String,
    /// What kind of port it is, as far as the system says.
    pub kind: String,
}

/// The serial ports the system lists (without udev: sysfs scan on Linux); `/dev/rfcomm*` bound
/// Bluetooth SPP ports are added when present.
///
/// # Errors
/// [`LinkError::Io`] when the system cannot enumerate ports.
pub fn list_ports() -> Result<Vec<PortInfo>, LinkError> {
    let ports =
        serialport::available_ports().map_err(|e| LinkError::Io { what: "serial ports".into(), why: e.to_string() })?;
    let mut out: Vec<PortInfo> = ports
        .into_iter()
        .map(|p| PortInfo {
            kind: match p.port_type {
                serialport::SerialPortType::UsbPort(u) => format!("USB {:04x}:{:04x}", u.vid, u.pid),
                serialport::SerialPortType::BluetoothPort => "Bluetooth".into(),
                serialport::SerialPortType::PciPort => "PCI".into(),
                serialport::SerialPortType::Unknown => "serial".into(),
            },
            path: p.port_name,
        })
        .collect();
    if let Ok(dir) = std::fs::read_dir("/dev") {
        for e in dir.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = format!("/dev/{name}");
            if name.starts_with("rfcomm") && !out.iter().any(|p| p.path == path) {
                out.push(PortInfo { path, kind: "Bluetooth SPP".into() });
            }
        }
    }
    Ok(out)
}

/// Parses `PATH[@BAUD]`.
///
/// # Errors
/// A [`SpecError`] naming the bad baud rate or the missing path.
pub fn parse_spec(spec: &str) -> Result<(String, u32), SpecError> {
    match spec.rsplit_once('@') {
        Some((p, b)) => {
            let baud = b
                .parse::<u32>()
                .ok()
                .filter(|&b| b > 0)
                .ok_or_else(|| SpecError::Baud { baud: b.to_string(), spec: spec.to_string() })?;
            if p.is_empty() {
                return Err(SpecError::NoPath(spec.to_string()));
            }
            Ok((p.to_string(), baud))
        }
        None if spec.is_empty() => Err(SpecError::NoPath(String::new())),
        None => Ok((spec.to_string(), DEFAULT_BAUD)),
    }
}

/// Why a link spec (`serial:PATH[@BAUD]`, `ble:NAME`) does not parse.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SpecError {
    /// The baud rate is not a positive number.
    #[error("baud rate '{baud}' in '{spec}' is not a positive number")]
    Baud {
        /// The text after `@`.
        baud: String,
        /// The whole spec.
        spec: String,
    },
    /// No device path (`serial:` alone, or `serial:@9600`).
    #[error("no device path in 'serial:{0}'")]
    NoPath(String),
    /// No device name after `ble:`.
    #[error("no device name after 'ble:'")]
    NoName,
    /// Neither `serial:` nor `ble:`.
    #[error("'{0}': expected serial:PATH[@BAUD] or ble:NAME")]
    Unknown(String),
}

impl crate::error::Kind for SpecError {
    /// A bad spec is bad input (a link that does not open is a link failure).
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::BadInput
    }
}

/// A serial port opened by path and baud rate (8N1, no flow control).
pub struct SerialTransport {
    path: String,
    baud: u32,
    port: Option<Box<dyn serialport::SerialPort>>,
}

impl SerialTransport {
    /// Opens `path` at `baud`.
    ///
    /// # Errors
    /// [`LinkError::Open`] naming the path and the system's reason.
    pub fn open(path: &str, baud: u32) -> Result<Self, LinkError> {
        let mut t = Self { path: path.to_string(), baud, port: None };
        t.reopen()?;
        Ok(t)
    }

    /// Wraps an already open port (the pseudo-terminal of the simulated robot).
    pub fn from_port(port: Box<dyn serialport::SerialPort>, name: &str) -> Self {
        Self { path: name.to_string(), baud: port.baud_rate().unwrap_or(DEFAULT_BAUD), port: Some(port) }
    }

    fn io(&self, e: impl std::fmt::Display) -> LinkError {
        LinkError::Io { what: self.path.clone(), why: e.to_string() }
    }
}

impl Transport for SerialTransport {
    fn write_all(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        let path = self.path.clone();
        let port = self.port.as_mut().ok_or_else(|| LinkError::Closed(path.clone()))?;
        match port.write_all(bytes) {
            Ok(()) => Ok(()),
            Err(e) if matches!(e.kind(), ErrorKind::BrokenPipe | ErrorKind::NotConnected) => {
                self.port = None;
                Err(LinkError::Closed(path))
            }
            Err(e) => Err(self.io(e)),
        }
    }

    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        let path = self.path.clone();
        let port = self.port.as_mut().ok_or_else(|| LinkError::Closed(path.clone()))?;
        // serialport treats a zero timeout as "return at once".
        port.set_timeout(timeout.max(Duration::from_millis(1)))
            .map_err(|e| LinkError::Io { what: path.clone(), why: e.to_string() })?;
        match port.read(buf) {
            Ok(0) => {
                self.port = None;
                Err(LinkError::Closed(path))
            }
            Ok(n) => Ok(n),
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted) => Ok(0),
            Err(e) => {
                // EIO on a pty whose other end closed, BrokenPipe on a dropped rfcomm link.
                self.port = None;
                Err(LinkError::Closed(format!("{path} ({e})")))
            }
        }
    }

    fn reopen(&mut self) -> Result<(), LinkError> {
        self.port = None;
        let port = serialport::new(&self.path, self.baud)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .flow_control(serialport::FlowControl::None)
            .timeout(Duration::from_millis(50))
            .open()
            .map_err(|e| LinkError::Open { what: self.path.clone(), why: e.to_string() })?;
        // Stale bytes from before (a robot that talked to nobody) are of no use.
        let _ = port.clear(serialport::ClearBuffer::Input);
        self.port = Some(port);
        Ok(())
    }

    fn describe(&self) -> String {
        format!("serial {} @ {} baud", self.path, self.baud)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs() {
        assert_eq!(parse_spec("/dev/rfcomm0"), Ok(("/dev/rfcomm0".into(), 9600)));
        assert_eq!(parse_spec("COM3@115200"), Ok(("COM3".into(), 115_200)));
        assert!(parse_spec("/dev/x@fast").is_err());
        assert!(parse_spec("").is_err());
    }
}
