//! The Bluetooth LE transport (`btleplug`): scan, connect by name, and talk through a serial
//! service, the Nordic UART Service or the HM-10 style FFE0/FFE1 one.
//!
//! Start-up runs on its own thread with its own tokio runtime, and the caller waits on a channel
//! with a deadline ([`STARTUP_DEADLINE`]): a machine without Bluetooth, or a system bus that
//! accepts and never answers (where even a tokio timeout does not fire), yields
//! [`LinkError::BleUnavailable`] within that time and the rest of the program keeps working.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::Duration;

use super::link::{LinkError, Transport};

/// How long BLE start-up (manager and adapter) may take.
pub const STARTUP_DEADLINE: Duration = Duration::from_secs(3);
/// How long to scan for a named device.
pub const SCAN_TIME: Duration = Duration::from_secs(8);

/// Nordic UART Service.
pub const NUS_SERVICE: &str = "6e400001-b5a3-f393-e0a9-e50e24dcca9e";
/// NUS RX characteristic (the host writes here).
pub const NUS_RX: &str = "6e400002-b5a3-f393-e0a9-e50e24dcca9e";
/// NUS TX characteristic (the device notifies here).
pub const NUS_TX: &str = "6e400003-b5a3-f393-e0a9-e50e24dcca9e";
/// HM-10 serial service.
pub const HM10_SERVICE: &str = "0000ffe0-0000-1000-8000-00805f9b34fb";
/// HM-10 serial characteristic (write and notify).
pub const HM10_CHAR: &str = "0000ffe1-0000-1000-8000-00805f9b34fb";

enum Cmd {
    Write(Vec<u8>),
}

/// A connected BLE serial link.
pub struct BleTransport {
    name: String,
    tx: tokio::sync::mpsc::UnboundedSender<Cmd>,
    rx: Receiver<Result<Vec<u8>, String>>,
    pending: Vec<u8>,
}

fn unavailable(e: impl std::fmt::Display) -> LinkError {
    LinkError::BleUnavailable(e.to_string())
}

/// Waits for the BLE thread's first answer with a deadline.
fn wait<T>(rx: &Receiver<Result<T, LinkError>>, deadline: Duration, what: &str) -> Result<T, LinkError> {
    match rx.recv_timeout(deadline) {
        Ok(r) => r,
        Err(RecvTimeoutError::Timeout) => Err(unavailable(format!(
            "{what} did not answer within {:.0} s (is the system D-Bus / bluetoothd hung?)",
            deadline.as_secs_f64()
        ))),
        Err(RecvTimeoutError::Disconnected) => Err(unavailable(format!("{what} stopped without an answer"))),
    }
}

/// Names of the BLE devices seen in `scan` time.
///
/// # Errors
/// [`LinkError::BleUnavailable`] within [`STARTUP_DEADLINE`] when there is no usable adapter.
pub fn scan(scan: Duration) -> Result<Vec<String>, LinkError> {
    let (tx, rx) = mpsc::channel::<Result<Vec<String>, LinkError>>();
    let (ready_tx, ready_rx) = mpsc::channel::<Result<(), LinkError>>();
    spawn_runtime("ble-scan", move |rt| {
        rt.block_on(async move {
            let Some(adapter) = startup_reported(&ready_tx).await else { return };
            let _ = tx.send(scan_names(&adapter, scan).await);
        });
    })?;
    wait(&ready_rx, STARTUP_DEADLINE, "Bluetooth start-up")?;
    wait(&rx, scan + Duration::from_secs(3), "the BLE scan")
}

fn spawn_runtime(name: &str, f: impl FnOnce(&tokio::runtime::Runtime) + Send + 'static) -> Result<(), LinkError> {
    std::thread::Builder::new()
        .name(name.into())
        .spawn(move || match tokio::runtime::Builder::new_current_thread().enable_all().build() {
            Ok(rt) => f(&rt),
            Err(e) => log_err(&e),
        })
        .map(|_| ())
        .map_err(unavailable)
}

fn log_err(e: &dyn std::fmt::Display) {
    eprintln!("acotc: Bluetooth LE runtime: {e}");
}

/// [`startup`], telling the waiting caller on `ready` how it went.
async fn startup_reported(ready: &Sender<Result<(), LinkError>>) -> Option<btleplug::platform::Adapter> {
    match startup().await {
        Ok(a) => {
            let _ = ready.send(Ok(()));
            Some(a)
        }
        Err(e) => {
            let _ = ready.send(Err(e));
            None
        }
    }
}

async fn startup() -> Result<btleplug::platform::Adapter, LinkError> {
    use btleplug::api::Manager as _;
    let manager = btleplug::platform::Manager::new().await.map_err(unavailable)?;
    let adapters = manager.adapters().await.map_err(unavailable)?;
    adapters.into_iter().next().ok_or_else(|| unavailable("no Bluetooth adapter found"))
}

async fn scan_names(adapter: &btleplug::platform::Adapter, time: Duration) -> Result<Vec<String>, LinkError> {
    use btleplug::api::{Central as _, Peripheral as _};
    adapter.start_scan(btleplug::api::ScanFilter::default()).await.map_err(unavailable)?;
    tokio::time::sleep(time).await;
    let mut names = Vec::new();
    for p in adapter.peripherals().await.map_err(unavailable)? {
        if let Ok(Some(props)) = p.properties().await
            && let Some(n) = props.local_name.or(props.advertisement_name)
            && !names.contains(&n)
        {
            names.push(n);
        }
    }
    let _ = adapter.stop_scan().await;
    Ok(names)
}

impl BleTransport {
    /// Scans for a device called `name`, connects, and opens its serial service.
    ///
    /// # Errors
    /// [`LinkError::BleUnavailable`] within [`STARTUP_DEADLINE`] without a usable adapter;
    /// [`LinkError::BleDevice`] when the device is not found or has no serial service.
    pub fn connect(name: &str) -> Result<Self, LinkError> {
        let (ready_tx, ready_rx) = mpsc::channel::<Result<(), LinkError>>();
        let (conn_tx, conn_rx) = mpsc::channel::<Result<(), LinkError>>();
        let (data_tx, data_rx) = mpsc::channel::<Result<Vec<u8>, String>>();
        let (cmd_tx, cmd_rx) = tokio::sync::mpsc::unbounded_channel::<Cmd>();
        let wanted = name.to_string();
        spawn_runtime("ble-link", move |rt| {
            rt.block_on(async move {
                let Some(adapter) = startup_reported(&ready_tx).await else { return };
                link_task(adapter, wanted, conn_tx, data_tx, cmd_rx).await;
            });
        })?;
        wait(&ready_rx, STARTUP_DEADLINE, "Bluetooth start-up")?;
        wait(&conn_rx, SCAN_TIME + Duration::from_secs(10), "the BLE connection")?;
        Ok(Self { name: name.to_string(), tx: cmd_tx, rx: data_rx, pending: Vec::new() })
    }
}

/// Scans for [`SCAN_TIME`] for the device whose local or advertised name is `wanted`.
async fn find_device(
    adapter: &btleplug::platform::Adapter,
    wanted: &str,
) -> Result<btleplug::platform::Peripheral, LinkError> {
    use btleplug::api::{Central as _, Peripheral as _};
    adapter.start_scan(btleplug::api::ScanFilter::default()).await.map_err(unavailable)?;
    let t0 = std::time::Instant::now();
    while t0.elapsed() < SCAN_TIME {
        for p in adapter.peripherals().await.map_err(unavailable)? {
            if let Ok(Some(props)) = p.properties().await
                && (props.local_name.as_deref() == Some(wanted) || props.advertisement_name.as_deref() == Some(wanted))
            {
                let _ = adapter.stop_scan().await;
                return Ok(p);
            }
        }
        tokio::time::sleep(Duration::from_millis(250)).await;
    }
    let _ = adapter.stop_scan().await;
    Err(LinkError::BleDevice {
        name: wanted.to_string(),
        why: format!("not found in a {} s scan", SCAN_TIME.as_secs()),
    })
}

async fn link_task(
    adapter: btleplug::platform::Adapter,
    wanted: String,
    conn_tx: Sender<Result<(), LinkError>>,
    data_tx: Sender<Result<Vec<u8>, String>>,
    mut cmd_rx: tokio::sync::mpsc::UnboundedReceiver<Cmd>,
) {
    use btleplug::api::{CharPropFlags, Peripheral as _, WriteType};
    let dev = |why: String| LinkError::BleDevice { name: wanted.clone(), why };
    let p = match find_device(&adapter, &wanted).await {
        Ok(p) => p,
        Err(e) => {
            let _ = conn_tx.send(Err(e));
            return;
        }
    };
    if let Err(e) = p.connect().await {
        let _ = conn_tx.send(Err(dev(format!("cannot connect: {e}"))));
        return;
    }
    if let Err(e) = p.discover_services().await {
        let _ = conn_tx.send(Err(dev(format!("cannot list its services: {e}"))));
        return;
    }
    let chars = p.characteristics();
    let by = |u: &str| chars.iter().find(|c| c.uuid.to_string() == u).cloned();
    let (write_c, read_c) = match (by(NUS_RX), by(NUS_TX), by(HM10_CHAR)) {
        (Some(w), Some(r), _) => (w, r),
        (_, _, Some(c)) => (c.clone(), c),
        _ => {
            let _ =
                conn_tx.send(Err(dev("has neither the Nordic UART Service nor an HM-10 FFE1 characteristic".into())));
            return;
        }
    };
    // Received bytes: notifications of the robot's TX characteristic when it has them (the
    // Nordic UART Service and HM-10 modules do), else its value read every 20 ms.
    let notify = read_c.properties.contains(CharPropFlags::NOTIFY) && p.subscribe(&read_c).await.is_ok();
    let mut notes = if notify {
        match p.notifications().await {
            Ok(stream) => Some(stream),
            Err(e) => {
                let _ = conn_tx.send(Err(dev(format!("cannot receive its notifications: {e}"))));
                return;
            }
        }
    } else {
        None
    };
    let _ = conn_tx.send(Ok(()));
    let write_type = if write_c.properties.contains(CharPropFlags::WRITE_WITHOUT_RESPONSE) {
        WriteType::WithoutResponse
    } else {
        WriteType::WithResponse
    };
    let mut last: Vec<u8> = Vec::new();
    loop {
        tokio::select! {
            cmd = cmd_rx.recv() => match cmd {
                Some(Cmd::Write(bytes)) => {
                    for chunk in bytes.chunks(20) {
                        if let Err(e) = p.write(&write_c, chunk, write_type).await {
                            let _ = data_tx.send(Err(e.to_string()));
                            return;
                        }
                    }
                }
                None => {
                    let _ = p.disconnect().await;
                    return;
                }
            },
            note = async {
                match notes.as_mut() {
                    Some(stream) => futures::StreamExt::next(stream).await,
                    None => std::future::pending().await,
                }
            } => match note {
                Some(n) if n.uuid == read_c.uuid => {
                    if data_tx.send(Ok(n.value)).is_err() {
                        return;
                    }
                }
                Some(_) => {}
                None => {
                    let _ = data_tx.send(Err("the notification stream ended".into()));
                    return;
                }
            },
            () = tokio::time::sleep(Duration::from_millis(20)), if notes.is_none() => {
                if read_c.properties.contains(CharPropFlags::READ) {
                    match p.read(&read_c).await {
                        Ok(v) if v != last && !v.is_empty() => {
                            last = v.clone();
                            if data_tx.send(Ok(v)).is_err() {
                                return;
                            }
                        }
                        Ok(_) => {}
                        Err(e) => {
                            let _ = data_tx.send(Err(e.to_string()));
                            return;
                        }
                    }
                }
            }
        }
    }
}

impl Transport for BleTransport {
    fn write_all(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        self.tx.send(Cmd::Write(bytes.to_vec())).map_err(|_| LinkError::Closed(format!("BLE {}", self.name)))
    }
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        if self.pending.is_empty() {
            match self.rx.recv_timeout(timeout) {
                Ok(Ok(b)) => self.pending = b,
                Ok(Err(e)) => return Err(LinkError::Io { what: format!("BLE {}", self.name), why: e }),
                Err(RecvTimeoutError::Timeout) => return Ok(0),
                Err(RecvTimeoutError::Disconnected) => return Err(LinkError::Closed(format!("BLE {}", self.name))),
            }
        }
        let n = self.pending.len().min(buf.len());
        buf[..n].copy_from_slice(&self.pending[..n]);
        self.pending.drain(..n);
        Ok(n)
    }
    fn describe(&self) -> String {
        format!("Bluetooth LE {}", self.name)
    }
}
