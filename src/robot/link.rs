//! One byte-transport trait for every link (serial / Bluetooth SPP, BLE, in-process), and the
//! host-side [`RobotLink`] that frames protocol lines over any of them.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::Duration;

use super::protocol::{self, Decoder, Frame, FromRobot, Message, ToRobot};

/// Errors of a link.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LinkError {
    /// The device could not be opened.
    #[error("cannot open {what}: {why}")]
    Open {
        /// The device (path, BLE name, …).
        what: String,
        /// The system's reason.
        why: String,
    },
    /// The other end is gone (port closed, device vanished, peer dropped).
    #[error("link to {0} closed")]
    Closed(String),
    /// A read or write failed.
    #[error("i/o error on {what}: {why}")]
    Io {
        /// The device.
        what: String,
        /// The system's reason.
        why: String,
    },
    /// Bluetooth LE could not start (no adapter, no system bus, timeout).
    #[error("Bluetooth LE unavailable: {0}")]
    BleUnavailable(String),
    /// The named BLE device was not found or has no serial service.
    #[error("Bluetooth LE device {name}: {why}")]
    BleDevice {
        /// The device name asked for.
        name: String,
        /// What went wrong.
        why: String,
    },
    /// The transport cannot reconnect.
    #[error("{0} cannot reconnect")]
    NoReconnect(String),
}

/// A byte pipe to or from a robot: serial port, BLE serial service, in-process channel.
pub trait Transport: Send {
    /// Writes all of `bytes`.
    ///
    /// # Errors
    /// [`LinkError::Closed`] or [`LinkError::Io`].
    fn write_all(&mut self, bytes: &[u8]) -> Result<(), LinkError>;
    /// Reads what is available into `buf`, waiting at most `timeout`; `Ok(0)` on timeout.
    ///
    /// # Errors
    /// [`LinkError::Closed`] or [`LinkError::Io`].
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError>;
    /// Closes and opens the device again (after a dropped link).
    ///
    /// # Errors
    /// [`LinkError::Open`], or [`LinkError::NoReconnect`] for a transport that cannot.
    fn reopen(&mut self) -> Result<(), LinkError> {
        Err(LinkError::NoReconnect(self.describe()))
    }
    /// A short description for messages ("serial /dev/rfcomm0 @ 9600").
    fn describe(&self) -> String;
}

/// The host's side of a robot link: send replies, poll for requests.
pub trait RobotLink: Send {
    /// Sends one reply.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError>;
    /// Waits at most `timeout` for the next valid request.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    fn poll(&mut self, timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError>;
    /// Lines rejected so far (checksum, shape).
    fn rejected(&self) -> u64;
    /// Tries to open the link again.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    fn reconnect(&mut self) -> Result<(), LinkError>;
    /// A short description.
    fn describe(&self) -> String;
}

/// Frames protocol messages over a [`Transport`]: `In` is what this side receives; what it sends
/// is chosen per call ([`Framed::send_frame`] takes a frame of any message type). The host uses
/// `Framed<FromRobot>` (a [`RobotLink`]); the simulated robot `Framed<ToRobot>`.
pub struct Framed<In: Message> {
    transport: Box<dyn Transport>,
    decoder: Decoder<In>,
    queue: std::collections::VecDeque<Frame<In>>,
    buf: Vec<u8>,
}

impl<In: Message> Framed<In> {
    /// Frames over `transport`.
    pub fn new(transport: Box<dyn Transport>) -> Self {
        Self { transport, decoder: Decoder::new(), queue: Default::default(), buf: vec![0; 256] }
    }
    /// Sends one frame of any message type.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    pub fn send_frame<Out: Message>(&mut self, frame: &Frame<Out>) -> Result<(), LinkError> {
        self.transport.write_all(protocol::encode(frame).as_bytes())
    }
    /// Sends raw bytes (fault injection).
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    pub fn send_raw(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        self.transport.write_all(bytes)
    }
    /// Reads raw bytes, waiting at most `timeout` (for callers that decode themselves).
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    pub fn read_raw(&mut self, timeout: Duration) -> Result<Vec<u8>, LinkError> {
        let n = self.transport.read(&mut self.buf, timeout)?;
        Ok(self.buf[..n].to_vec())
    }
    /// Feeds bytes read elsewhere into the decoder.
    pub fn feed(&mut self, bytes: &[u8]) {
        let frames = self.decoder.feed(bytes);
        self.queue.extend(frames);
    }
    /// The next frame already decoded, without reading.
    pub fn pop_frame(&mut self) -> Option<Frame<In>> {
        self.queue.pop_front()
    }
    /// The next valid frame, waiting at most `timeout`.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    pub fn next_frame(&mut self, timeout: Duration) -> Result<Option<Frame<In>>, LinkError> {
        if let Some(f) = self.queue.pop_front() {
            return Ok(Some(f));
        }
        let deadline = std::time::Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            let n = self.transport.read(&mut self.buf, left)?;
            if n > 0 {
                let frames = self.decoder.feed(&self.buf[..n]);
                self.queue.extend(frames);
                if let Some(f) = self.queue.pop_front() {
                    return Ok(Some(f));
                }
            }
            if left.is_zero() || (n == 0 && std::time::Instant::now() >= deadline) {
                return Ok(None);
            }
        }
    }
    /// The decoder (counters).
    pub fn decoder(&self) -> &Decoder<In> {
        &self.decoder
    }
    /// Reopens the transport and drops any partial line.
    ///
    /// # Errors
    /// A [`LinkError`] from the transport.
    pub fn reopen(&mut self) -> Result<(), LinkError> {
        self.transport.reopen()?;
        self.decoder.reset();
        self.queue.clear();
        Ok(())
    }
    /// The transport's description.
    pub fn describe(&self) -> String {
        self.transport.describe()
    }
}

impl RobotLink for Framed<FromRobot> {
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError> {
        self.send_frame(frame)
    }
    fn poll(&mut self, timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError> {
        self.next_frame(timeout)
    }
    fn rejected(&self) -> u64 {
        self.decoder.rejected()
    }
    fn reconnect(&mut self) -> Result<(), LinkError> {
        self.reopen()
    }
    fn describe(&self) -> String {
        Framed::describe(self)
    }
}

/// An in-process byte pipe end (one of a [`mem_pair`]).
pub struct MemTransport {
    tx: Option<Sender<Vec<u8>>>,
    rx: Receiver<Vec<u8>>,
    pending: Vec<u8>,
    name: &'static str,
}

/// Two connected in-process transports: what one writes the other reads.
pub fn mem_pair() -> (MemTransport, MemTransport) {
    let (a_tx, b_rx) = mpsc::channel();
    let (b_tx, a_rx) = mpsc::channel();
    (
        MemTransport { tx: Some(a_tx), rx: a_rx, pending: Vec::new(), name: "host end" },
        MemTransport { tx: Some(b_tx), rx: b_rx, pending: Vec::new(), name: "robot end" },
    )
}

impl MemTransport {
    /// Closes this end: the peer's reads and writes fail with [`LinkError::Closed`].
    pub fn close(&mut self) {
        self.tx = None;
    }
}

impl Transport for MemTransport {
    fn write_all(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        let closed = || LinkError::Closed(format!("in-process link ({})", self.name));
        self.tx.as_ref().ok_or_else(closed)?.send(bytes.to_vec()).map_err(|_| closed())
    }
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        if self.pending.is_empty() {
            match self.rx.recv_timeout(timeout) {
                Ok(b) => self.pending = b,
                Err(RecvTimeoutError::Timeout) => return Ok(0),
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(LinkError::Closed(format!("in-process link ({})", self.name)));
                }
            }
            while let Ok(more) = self.rx.try_recv() {
                self.pending.extend(more);
                if self.pending.len() >= buf.len() {
                    break;
                }
            }
        }
        let n = self.pending.len().min(buf.len());
        buf[..n].copy_from_slice(&self.pending[..n]);
        self.pending.drain(..n);
        Ok(n)
    }
    fn describe(&self) -> String {
        "simulated robot (in process)".into()
    }
}

impl crate::error::Kind for LinkError {
    /// Every link error is a link failure (bad link *specs* are caught before a link opens).
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::LinkFailure
    }
}
