//! Opening a real robot link from a description: the one way the CLI (`--robot serial:…`,
//! `--robot ble:…`) and the window (serial port and BLE device pickers) connect.

use super::link::{Framed, LinkError, RobotLink};
use super::{ble, serial};

/// A real robot to connect to (the simulated one is run by the caller, in process).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinkSpec {
    /// A serial port: Bluetooth SPP (`/dev/rfcomm0`, `COM3`), USB serial or a pseudo-terminal.
    Serial {
        /// The device path.
        path: String,
        /// The baud rate.
        baud: u32,
    },
    /// A Bluetooth LE serial service, found by its advertised name.
    Ble {
        /// The device name.
        name: String,
    },
}

impl std::str::FromStr for LinkSpec {
    type Err = serial::SpecError;
    /// Parses `serial:PATH[@BAUD]` or `ble:NAME`.
    fn from_str(spec: &str) -> Result<Self, serial::SpecError> {
        if let Some(rest) = spec.strip_prefix("serial:") {
            let (path, baud) = serial::parse_spec(rest)?;
            Ok(LinkSpec::Serial { path, baud })
        } else if let Some(name) = spec.strip_prefix("ble:") {
            if name.trim().is_empty() {
                return Err(serial::SpecError::NoName);
            }
            Ok(LinkSpec::Ble { name: name.trim().to_string() })
        } else {
            Err(serial::SpecError::Unknown(spec.to_string()))
        }
    }
}

impl std::fmt::Display for LinkSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkSpec::Serial { path, baud } => write!(f, "serial:{path}@{baud}"),
            LinkSpec::Ble { name } => write!(f, "ble:{name}"),
        }
    }
}

/// Opens the link: the transport, framed as the host's [`RobotLink`].
///
/// # Errors
/// The transport's [`LinkError`] (the port cannot be opened, no BLE adapter, no such device).
pub fn open(spec: &LinkSpec) -> Result<Box<dyn RobotLink>, LinkError> {
    Ok(match spec {
        LinkSpec::Serial { path, baud } => Box::new(Framed::new(Box::new(serial::SerialTransport::open(path, *baud)?))),
        LinkSpec::Ble { name } => Box::new(Framed::new(Box::new(ble::BleTransport::connect(name)?))),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_print() {
        let s: LinkSpec = "serial:/dev/rfcomm0@9600".parse().expect("serial");
        assert_eq!(s, LinkSpec::Serial { path: "/dev/rfcomm0".into(), baud: 9600 });
        assert_eq!(s.to_string(), "serial:/dev/rfcomm0@9600");
        assert_eq!("ble:BOEBOT".parse::<LinkSpec>(), Ok(LinkSpec::Ble { name: "BOEBOT".into() }));
        for bad in ["serial:", "ble:", "ble:  ", "usb:x", "", "serial:/dev/x@0", "serial:@9600"] {
            assert!(bad.parse::<LinkSpec>().is_err(), "{bad}");
        }
    }
}
