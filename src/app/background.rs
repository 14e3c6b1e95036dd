//! One piece of work on a worker thread at a time, polled from the UI thread each frame:
//! the automatic re-orientation search and the placement search take seconds, and the
//! window keeps drawing meanwhile.

use std::sync::mpsc::{Receiver, TryRecvError, channel};

pub struct Background<T> {
    rx: Option<Receiver<T>>,
}

impl<T> Default for Background<T> {
    fn default() -> Self {
        Self { rx: None }
    }
}

impl<T: Send + 'static> Background<T> {
    /// Starts `work` on a thread named `name`, unless one is under way (then nothing).
    pub fn start(
        &mut self,
        name: &str,
        work: impl FnOnce() -> T + Send + 'static,
    ) -> Result<(), String> {
        if self.rx.is_some() {
            return Ok(());
        }
        let (tx, rx) = channel();
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                let _ = tx.send(work());
            })
            .map_err(|e| format!("cannot start {name}: {e}"))?;
        self.rx = Some(rx);
        Ok(())
    }

    /// Whether work is under way.
    pub fn pending(&self) -> bool {
        self.rx.is_some()
    }

    /// The result once it is there; an error if the worker died without one.
    pub fn poll(&mut self) -> Option<Result<T, String>> {
        let rx = self.rx.as_ref()?;
        let out = match rx.try_recv() {
            Ok(r) => Ok(r),
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err("the worker stopped without a result".into()),
        };
        self.rx = None;
        Some(out)
    }
}
