//! The `.rrd` file sink of every cableloop recording: Rerun's file format, written as Rerun's
//! own `FileSink` writes it, with the encoding moved off the file writer's thread.
//!
//! Rerun's `FileSink` does everything on one thread of its own: each message is encoded
//! (Arrow IPC, then LZ4) and parsed back for the footer's manifest, and the footer is built
//! when the stream closes. For `recording.rrd` that thread was the whole critical path (48 M
//! instructions per recording, against 21 M for the caller that builds the chunks and 2 M for
//! the SDK's forwarding thread that hands them to the sink). Rerun's own encoder says where the
//! time could go (`re_log_encoding` 0.36, `Encoder::extend`: "TODO: call `.to_transport` in
//! parallel").
//!
//! This sink splits the same work:
//! - [`LogSink::send`] (on the SDK's forwarding thread) queues the message for the writer and
//!   hands it to one of the sink's encoder threads (one per core), which parses a chunk's
//!   record batch for the manifest (`re_sorbet::ChunkBatch`), as `FileSink` does, and encodes
//!   the message (with the LZ4 compression `FileSink` uses): a chunk's transport message is
//!   built from that parse ([`arrow_msg_transport`]; Rerun's `to_transport` parses the batch
//!   again only for its `is_static` flag), the other messages by `ToTransport`;
//! - the sink's writer thread takes the encodings in the order the messages were sent, appends
//!   the bytes (through a 256 KB buffer: `FileSink` makes one `write` per message), feeds each
//!   chunk and its byte span to the store's manifest builder (`RrdManifestBuilder`, exactly the
//!   calls of the encoder's own footer state), hands a complete store's manifest (the
//!   blueprint's, when its activation command arrives) to a thread that builds and encodes it
//!   while the writer goes on, and at the end writes the footer, framed as Rerun's encoder
//!   frames it ([`write_footer`]). At the first flush (all data written) it starts the file's
//!   `sync_data` on a thread of its own, so the device's write-back overlaps the footer's build;
//!   once the footer is written it syncs the file again, while Rerun's check of the manifests
//!   runs beside the sync ([`check_manifests`]; Rerun's encoder checks them before it writes
//!   the footer), so that the final sync before the rename (`report::publish`) finds nothing
//!   left to write.
//!
//! The bytes are those of Rerun's `Encoder` fed the same messages up to the footer, and the
//! footer reads back (by Rerun's footer reader) as the same manifests (tested below; Rerun's
//! own footer bytes, even their length, differ from one encoding to the next). The one
//! `unsafe` call is the encoder's public API for writing pre-encoded messages; it does not
//! touch memory unsafely, it asks the caller to keep the stream consistent, which the comment
//! at the call says how we do.

use re_protos::log_msg::v1alpha1 as proto;
use rerun::external::arrow::ipc::writer::StreamWriter;
use rerun::external::crossbeam;
use rerun::external::re_log_encoding::external::lz4_flex;
use rerun::external::re_log_encoding::{
    Compression, CrateVersion, Encodable, EncodeError, Encoder, EncodingOptions, MessageHeader,
    MessageKind, RawRrdManifest, RrdManifestBuilder, StreamFooter, ToTransport,
};
use rerun::external::re_log_types::{ArrowMsg, LogMsg, StoreId};
use rerun::sink::{LogSink, SinkFlushError};
use std::collections::HashMap;
use std::io::{BufWriter, Write};
use std::sync::mpsc::{Receiver, Sender, SyncSender, channel, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

/// The options `FileSink` writes with: protobuf framing, LZ4 ("we always compress on disk").
const OPTIONS: EncodingOptions = EncodingOptions::PROTOBUF_COMPRESSED;

/// A message encoded for the file, with what its store's manifest needs of it.
struct Encoded {
    transport: <LogMsg as ToTransport>::Output,
    /// The chunk of a data message (`ArrowMsg`) and its store.
    chunk: Option<(StoreId, re_sorbet::ChunkBatch)>,
    /// The store this message completes (a blueprint's activation command).
    completes: Option<StoreId>,
}

/// A message's encoding, done by one of the encoders, delivered once.
type Pending = Receiver<Result<Encoded, String>>;

/// What the writer is asked to do, in the order the messages were sent.
enum Command {
    /// Append this message when its encoding arrives.
    Write(Pending),
    Flush(SyncSender<Result<(), String>>),
}

/// A builder for one of the sink's threads, named `cableloop_rrd_<name>`.
fn thread(name: &str) -> std::thread::Builder {
    std::thread::Builder::new().name(format!("cableloop_rrd_{name}"))
}

/// A message for an encoder thread, and where its encoding goes.
type Job = (LogMsg, SyncSender<Result<Encoded, String>>);

/// How the writer ended: `None` while it runs (or was never joined), then its result.
#[derive(Default)]
pub(crate) struct Finished(Mutex<Option<Result<(), String>>>);

impl Finished {
    fn set(&self, result: Result<(), String>) {
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
    }

    /// The writer's result once it has written the footer (or failed); `None` while it runs.
    /// Dropping the recording stream drops the sink, which joins the writer, so after the drop
    /// this is `Some`.
    pub(crate) fn result(&self) -> Option<Result<(), String>> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// Writes an `.rrd` stream to the `out` of [`RrdSink::new`] (a file; a buffer in the tests).
pub(crate) struct RrdSink {
    /// The writer's and the encoders' queues (both senders are `Sync`); taken when dropped.
    tx: Option<Sender<Command>>,
    jobs: Option<crossbeam::channel::Sender<Job>>,
    writer: Option<JoinHandle<()>>,
    encoders: Vec<JoinHandle<()>>,
    /// The first error of `send` (the writer never sees the message then).
    send_error: Mutex<Option<String>>,
    finished: Arc<Finished>,
}

impl RrdSink {
    /// Starts the writer on `out`; `finished` says when the footer is written. `file`, the file
    /// behind `out` if there is one, is synced once the data are written (at the first flush),
    /// while the footer is built, so that the caller's final sync has only the footer left.
    pub(crate) fn new<W: Write + Send + 'static>(
        out: W,
        file: Option<std::fs::File>,
    ) -> std::io::Result<(Self, Arc<Finished>)> {
        let (tx, rx) = channel();
        let (jobs, jobs_rx) = crossbeam::channel::unbounded::<Job>();
        let finished = Arc::new(Finished::default());
        let report = Arc::clone(&finished);
        let writer = thread("writer").spawn(move || report.set(write_stream(out, file, &rx)))?;
        let n = std::thread::available_parallelism().map_or(1, |n| n.get());
        let encoders = (0..n)
            .map(|k| {
                let jobs = jobs_rx.clone();
                thread(&format!("encoder_{k}")).spawn(move || {
                    for (msg, done) in jobs {
                        done.send(encode(&msg)).ok();
                    }
                })
            })
            .collect::<std::io::Result<_>>()?;
        let sink = Self {
            tx: Some(tx),
            jobs: Some(jobs),
            writer: Some(writer),
            encoders,
            send_error: Mutex::new(None),
            finished: Arc::clone(&finished),
        };
        Ok((sink, finished))
    }

    fn command(&self, cmd: Command) -> bool {
        self.tx.as_ref().is_some_and(|tx| tx.send(cmd).is_ok())
    }

    fn fail(&self, message: String) {
        let mut e = self.send_error.lock().unwrap_or_else(|e| e.into_inner());
        e.get_or_insert(message);
    }
}

/// Encodes `msg` as `FileSink`'s encoder would, and parses its chunk as the encoder's footer
/// state does (`re_log_encoding` 0.36, `Encoder::append` and `FooterState::append`).
///
/// A data message's transport is built by [`arrow_msg_transport`] from the chunk parsed here
/// for the manifest: Rerun's `to_transport` parses the same record batch once more only to say
/// whether the chunk is static (`re_sorbet::is_static_chunk`), a fifth of the encoders' time.
fn encode(msg: &LogMsg) -> Result<Encoded, String> {
    match msg {
        LogMsg::ArrowMsg(store, m) => {
            let batch = re_sorbet::ChunkBatch::try_from(&m.batch)
                .map_err(|e| format!("cannot index a chunk for the footer: {e}"))?;
            let transport = arrow_msg_transport(store, m, batch.is_static())
                .map_err(|e| format!("cannot encode a message: {e}"))?;
            Ok(Encoded {
                transport,
                chunk: Some((store.clone(), batch)),
                completes: None,
            })
        }
        LogMsg::BlueprintActivationCommand(cmd) => Ok(Encoded {
            transport: to_transport(msg)?,
            chunk: None,
            completes: Some(cmd.blueprint_id.clone()),
        }),
        LogMsg::SetStoreInfo(_) => Ok(Encoded {
            transport: to_transport(msg)?,
            chunk: None,
            completes: None,
        }),
    }
}

fn to_transport(msg: &LogMsg) -> Result<<LogMsg as ToTransport>::Output, String> {
    msg.to_transport(OPTIONS.compression)
        .map_err(|e| format!("cannot encode a message: {e}"))
}

/// A data message in its transport form, as Rerun's `to_transport` builds it
/// (`re_log_encoding` 0.36, `arrow_msg_app_to_transport` and `encode_arrow`): the record batch
/// as an Arrow IPC stream (schema, batch, end), LZ4-compressed as a block, with its
/// uncompressed size; `is_static` is the parsed chunk's, where Rerun parses the batch again
/// for it. The unit tests compare the bytes with Rerun's encoder's.
fn arrow_msg_transport(
    store: &StoreId,
    m: &ArrowMsg,
    is_static: bool,
) -> Result<<LogMsg as ToTransport>::Output, Box<dyn std::error::Error>> {
    let mut ipc = Vec::new();
    {
        let mut w = StreamWriter::try_new(&mut ipc, m.batch.schema_ref().as_ref())?;
        w.write(&m.batch)?;
        w.finish()?;
    }
    let uncompressed_size = u64::try_from(ipc.len())?;
    let payload = match OPTIONS.compression {
        Compression::Off => ipc,
        Compression::LZ4 => lz4_flex::block::compress(&ipc),
    };
    Ok(proto::log_msg::Msg::ArrowMsg(proto::ArrowMsg {
        store_id: Some(store.clone().into()),
        chunk_id: Some(m.chunk_id.into()),
        compression: re_protos::common::v1alpha1::Compression::from(OPTIONS.compression) as i32,
        uncompressed_size,
        encoding: proto::Encoding::ArrowIpc as i32,
        payload: payload.into(),
        is_static: Some(is_static),
    }))
}

/// The writer thread: every message in order, then the footer with each store's manifest.
/// `file` is synced twice: at the first flush (the data), on a thread of its own, and once
/// the footer is written (the rest), while the footer's manifests are checked
/// ([`check_manifests`]); both are joined before this returns, so that the caller's own sync
/// before the rename finds nothing left to write.
fn write_stream<W: Write>(
    out: W,
    file: Option<std::fs::File>,
    rx: &Receiver<Command>,
) -> Result<(), String> {
    let mut syncing = None;
    let written = write_messages(out, file, rx, &mut syncing);
    std::thread::scope(|s| {
        let checking = written
            .as_ref()
            .map(|m| thread("check").spawn_scoped(s, || check_manifests(m)));
        let synced = match syncing.map(JoinHandle::join) {
            // The footer is written: sync it too (a failed stream's file is never renamed).
            Some(Ok(Ok(f))) if written.is_ok() => f
                .sync_all()
                .map_err(|e| format!("cannot sync the recording: {e}")),
            Some(Ok(Ok(_))) | None => Ok(()),
            Some(Ok(Err(e))) => Err(format!("cannot sync the recording: {e}")),
            Some(Err(_)) => Err("the recording's sync panicked".into()),
        };
        let checked = match (&written, checking) {
            (Err(e), _) => Err(e.clone()),
            (Ok(_), Ok(Ok(h))) => h
                .join()
                .unwrap_or_else(|_| Err("the footer's check panicked".into())),
            // A check whose thread did not start is done here.
            (Ok(m), _) => check_manifests(m),
        };
        checked.and(synced)
    })
}

/// The check Rerun's encoder makes of every manifest before it writes it
/// (`RawRrdManifest::to_transport` calls `sanity_check_cheap`: the columns the footer's
/// readers need, their types and names against the recording's schema). Here it runs after the
/// footer is written, while the file is synced, instead of on the critical path before the
/// write (it was a third of the footer's time, 0.4–0.7 ms of `recording.rrd`): a manifest that
/// fails it fails the recording, whose temporary file is then never renamed into place.
fn check_manifests(manifests: &[RawRrdManifest]) -> Result<(), String> {
    for m in manifests {
        m.sanity_check_cheap().map_err(|e| {
            format!(
                "the footer's manifest of store {:?} is malformed: {e}",
                m.store_id
            )
        })?;
    }
    Ok(())
}

/// A `Write` that counts the bytes written through it: the footer's frame gives its own
/// offset in the stream.
struct Counting<W> {
    inner: W,
    written: u64,
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.written += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// A store's manifest in its transport form, built and encoded as the encoder's own footer
/// does it (`RrdManifestBuilder::build`, then `RawRrdManifest::to_transport`: the recording's
/// schema and the manifest's data each to Arrow IPC), with the manifest itself for its check
/// ([`check_manifests`]). The two parts of the encoding are independent and run on two
/// threads: the last store's manifest is the only work left when the last chunk is written,
/// and by then the other core is idle.
fn encode_manifest(
    store: StoreId,
    b: RrdManifestBuilder,
) -> Result<(proto::RrdManifest, RawRrdManifest), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot build the footer's manifest: {e}");
    let m = b.build(store).map_err(|e| fail(&e))?;
    let data = || -> re_protos::common::v1alpha1::DataframePart { m.data.clone().into() };
    let encoded = std::thread::scope(|s| {
        let encoding = thread("manifest_data").spawn_scoped(s, data);
        let schema = re_protos::common::v1alpha1::Schema::try_from(&m.sorbet_schema);
        // A part whose thread did not start is done here.
        let data = match encoding {
            Ok(h) => h.join().map_err(|_| {
                "cannot build the footer's manifest: its encoding panicked".to_owned()
            })?,
            Err(_) => data(),
        };
        Ok::<_, String>(proto::RrdManifest {
            store_id: Some(m.store_id.clone().into()),
            sorbet_schema_sha256: Some(m.sorbet_schema_sha256.to_vec().into()),
            sorbet_schema: Some(schema.map_err(|e| fail(&e))?),
            data: Some(data),
        })
    })?;
    Ok((encoded, m))
}

fn write_messages<W: Write>(
    out: W,
    mut file: Option<std::fs::File>,
    rx: &Receiver<Command>,
    syncing: &mut Option<JoinHandle<std::io::Result<std::fs::File>>>,
) -> Result<Vec<RawRrdManifest>, String> {
    let err = |e: EncodeError| format!("cannot write the recording: {e}");
    // One `write` per message, as `FileSink` (unbuffered) does, costs a system call each;
    // a buffer makes them a few.
    let counting = Counting {
        inner: BufWriter::with_capacity(1 << 18, out),
        written: 0,
    };
    let mut encoder = Encoder::new_eager(CrateVersion::LOCAL, OPTIONS, counting).map_err(err)?;
    let mut building: HashMap<StoreId, RrdManifestBuilder> = HashMap::new();
    // A complete store's manifest is built and encoded on a thread of its own while the
    // writer goes on (the blueprint's, long before the recording's last chunk).
    type Encoding = JoinHandle<Result<(proto::RrdManifest, RawRrdManifest), String>>;
    let mut complete: HashMap<StoreId, Encoding> = HashMap::new();
    for cmd in rx {
        match cmd {
            Command::Write(pending) => {
                let e = pending
                    .recv()
                    .map_err(|_| "an encoder of the recording stopped".to_owned())??;
                // SAFETY (a contract on the stream, not on memory): the message must be encoded
                // with the encoder's settings; `encode` uses the same `OPTIONS`. The call turns
                // the encoder's own footer off, which is why the manifests are built here.
                let (span, size) = unsafe { encoder.append_transport_without_footer(&e.transport) }
                    .map_err(err)?;
                if let Some((store, batch)) = e.chunk {
                    if complete.contains_key(&store) {
                        return Err(format!("a chunk of store {store:?} after it was complete"));
                    }
                    building
                        .entry(store)
                        .or_default()
                        .append(&batch, span, size)
                        .map_err(|e| format!("cannot index a chunk for the footer: {e}"))?;
                }
                if let Some(store) = e.completes
                    && let Some(b) = building.remove(&store)
                {
                    let id = store.clone();
                    let encoding = thread("manifest")
                        .spawn(move || encode_manifest(id, b))
                        .map_err(|e| format!("cannot start the footer's thread: {e}"))?;
                    complete.insert(store, encoding);
                }
            }
            Command::Flush(done) => {
                let flushed = encoder.flush_blocking().map_err(err);
                if flushed.is_ok()
                    && let Some(f) = file.take()
                {
                    // The device's write-back of the data overlaps the footer's build (without
                    // a thread for it, the final sync does it all).
                    *syncing = thread("sync").spawn(move || f.sync_data().map(|()| f)).ok();
                }
                done.send(flushed).ok();
            }
        }
    }
    let mut manifests = Vec::new();
    for (store, b) in building {
        manifests.push(encode_manifest(store, b)?);
    }
    for (_, encoding) in complete {
        manifests.push(
            encoding
                .join()
                .map_err(|_| "the footer's thread panicked".to_owned())??,
        );
    }
    let (manifests, raw): (Vec<_>, Vec<_>) = manifests.into_iter().unzip();
    let mut counting = encoder.into_inner().map_err(err)?;
    write_footer(&mut counting, &proto::RrdFooter { manifests })
        .map_err(|e| format!("cannot write the recording: {e}"))?;
    let mut out = counting
        .inner
        .into_inner()
        .map_err(|e| format!("cannot write the recording: {}", e.error()))?;
    out.flush()
        .map_err(|e| format!("cannot write the recording: {e}"))?;
    Ok(raw)
}

/// The stream's end, framed as Rerun's encoder frames it (`re_log_encoding` 0.36,
/// `Encoder::finish_impl`): the `End` message's header, the footer (its manifests in any
/// order: Rerun's own come from a `HashMap`), and the stream footer that points at it with its
/// checksum.
fn write_footer<W: Write>(
    w: &mut Counting<W>,
    footer: &proto::RrdFooter,
) -> Result<(), Box<dyn std::error::Error>> {
    use re_protos::external::prost::Message as _;
    let mut header = Vec::new();
    MessageHeader {
        kind: MessageKind::End,
        len: footer.encoded_len() as u64,
    }
    .to_rrd_bytes(&mut header)?;
    w.write_all(&header)?;
    let footer_offset = w.written;
    let mut bytes = Vec::new();
    footer.to_rrd_bytes(&mut bytes)?;
    w.write_all(&bytes)?;
    let mut stream_footer = Vec::new();
    StreamFooter::from_rrd_footer_bytes(footer_offset, &bytes).to_rrd_bytes(&mut stream_footer)?;
    w.write_all(&stream_footer)?;
    Ok(())
}

impl LogSink for RrdSink {
    /// Queues `msg` for the writer and hands it to an encoder: messages are encoded in
    /// parallel and appended in the order they were sent.
    fn send(&self, msg: LogMsg) {
        let (done, pending) = sync_channel(1);
        let queued = self.command(Command::Write(pending));
        if !queued
            || self
                .jobs
                .as_ref()
                .is_none_or(|j| j.send((msg, done)).is_err())
        {
            self.fail("the recording's writer stopped".into());
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        if let Some(message) = self
            .send_error
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
        {
            return Err(SinkFlushError::Failed { message });
        }
        let (done, flushed) = sync_channel(1);
        let gone = || SinkFlushError::Failed {
            message: match self.finished.result() {
                Some(Err(e)) => e,
                _ => "the recording's writer stopped".into(),
            },
        };
        if !self.command(Command::Flush(done)) {
            return Err(gone());
        }
        match flushed.recv_timeout(timeout) {
            Ok(r) => r.map_err(|message| SinkFlushError::Failed { message }),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Err(SinkFlushError::Timeout),
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Err(gone()),
        }
    }

    /// Like `FileSink`: the footer is written when the sink is dropped.
    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Drop for RrdSink {
    fn drop(&mut self) {
        self.jobs.take();
        self.tx.take();
        let joined = self.writer.take().map(JoinHandle::join);
        for e in self.encoders.drain(..) {
            e.join().ok();
        }
        // A failed `send` left a stream without that message, whatever the writer then made of
        // the rest; a writer that panicked never said how it ended.
        if let Some(message) = self
            .send_error
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
        {
            self.finished.set(Err(message));
        } else if let Some(Err(_)) = joined {
            self.finished
                .set(Err("the recording's writer panicked".into()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use re_sdk_types::archetypes::{Points2D, Scalars};
    use rerun::RecordingStreamBuilder;
    use rerun::external::re_log_encoding::RrdFooter;
    use rerun::external::re_log_types::StoreKind;
    use rerun::log::TimeColumn;

    /// A `Write` into a buffer the test keeps, failing once `limit` bytes are written.
    #[derive(Clone)]
    struct Shared(Arc<Mutex<Vec<u8>>>, usize);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let mut v = self.0.lock().unwrap();
            if v.len() + buf.len() > self.1 {
                return Err(std::io::Error::other("disk full"));
            }
            v.extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The messages of a small recording as the SDK sends them to its sink: the recording's
    /// store info and properties, the run's blueprint (store info, 14 chunks, activation), a
    /// static chunk and columns of two entities.
    fn messages() -> Vec<LogMsg> {
        let (rec, storage) = RecordingStreamBuilder::new(super::super::APPLICATION_ID)
            .memory()
            .unwrap();
        super::super::blueprint::run_blueprint(20.0)
            .send(&rec)
            .unwrap();
        rec.log_static("world/frame", &Points2D::new([[0.0, 1.0], [2.0, 1.0]]))
            .unwrap();
        for (path, scale) in [("plots/a", 1.0), ("plots/b", -2.0)] {
            let t = TimeColumn::new_sequence("path", 0..50);
            let v: Vec<f64> = (0..50).map(|k| scale * f64::from(k).sin()).collect();
            let data = Scalars::update_fields()
                .with_scalars(v)
                .columns(vec![1; 50])
                .unwrap();
            rec.send_columns(path, [t], data).unwrap();
        }
        rec.set_time_sequence("path", 3);
        rec.log("world/p", &Points2D::new([[0.5, 0.5]])).unwrap();
        rec.flush_blocking().unwrap();
        storage.take()
    }

    /// What Rerun's own encoder writes for `msgs`, with or without its footer.
    fn rerun_encoder(msgs: &[LogMsg], footer: bool) -> Vec<u8> {
        let mut e = Encoder::new_eager(CrateVersion::LOCAL, OPTIONS, Vec::new()).unwrap();
        if !footer {
            e.do_not_emit_footer();
        }
        for m in msgs {
            e.append(m).unwrap();
        }
        e.finish().unwrap();
        e.into_inner().unwrap()
    }

    /// What this sink writes for `msgs` (flushed midway, as `save_atomic` flushes).
    fn this_sink(msgs: &[LogMsg], limit: usize) -> (Vec<u8>, Result<(), String>) {
        let out = Shared(Arc::default(), limit);
        let (sink, finished) = RrdSink::new(out.clone(), None).unwrap();
        let half = msgs.len() / 2;
        for m in &msgs[..half] {
            sink.send(m.clone());
        }
        let flushed = sink.flush_blocking(Duration::from_secs(60));
        for m in &msgs[half..] {
            sink.send(m.clone());
        }
        drop(sink);
        let result = finished
            .result()
            .expect("dropping the sink joins its writer");
        if flushed.is_err() {
            assert!(
                result.is_err(),
                "a failed flush, then a footer reported as written"
            );
        }
        let bytes = out.0.lock().unwrap().clone();
        (bytes, result)
    }

    /// The footer of an `.rrd` stream, read back by Rerun's own footer reader.
    fn footer(bytes: &[u8]) -> RrdFooter {
        use std::task::{Context, Poll, Waker};
        let mut file = tempfile::tempfile().unwrap();
        file.write_all(bytes).unwrap();
        // The reader is `async`; on a file it reads with `pread` and never waits.
        let read = std::pin::pin!(rerun::external::re_log_encoding::read_rrd_footer(&file));
        match read.poll(&mut Context::from_waker(Waker::noop())) {
            Poll::Ready(footer) => footer.unwrap().expect("a stream with a footer"),
            Poll::Pending => panic!("reading the footer of a file waited"),
        }
    }

    /// Everything before the footer is compared byte for byte, the footer by what Rerun's
    /// reader reads of it: Rerun's encoder writes the same stream with footers of different
    /// bytes, even of different lengths (51,430 or 51,494 bytes for both stores of
    /// `messages()`, measured over 40 encodings: a footer's schemas carry metadata maps, which
    /// Arrow's IPC writes in a `HashMap`'s order, and the manifests of several stores come in a
    /// `HashMap`'s order too). Each store's manifest is compared whole: its schema, the
    /// schema's hash and every column (each chunk's id, entity, byte offset and sizes, and its
    /// time ranges). `rerun rrd verify` (CI) reads every chunk of the real recordings through
    /// their footers' byte spans, and fails on a span that is off by 8 bytes (tried).
    fn assert_written_as_rerun_writes(msgs: &[LogMsg], what: &str) {
        let chunks = msgs
            .iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(..)))
            .count();
        assert!(chunks >= 4, "{what}: {chunks} chunks");
        let (ours, result) = this_sink(msgs, usize::MAX);
        result.unwrap();
        let data = rerun_encoder(msgs, false);
        let whole = rerun_encoder(msgs, true);
        assert!(whole.len() > data.len() + 1000, "{what}: no footer");
        assert!(ours.len() > data.len() + 1000, "{what}: no footer of ours");
        let first = ours.iter().zip(&data).position(|(a, b)| a != b);
        assert_eq!(first, None, "{what}: the messages differ");
        assert_same_footer(&ours, &whole, what);
    }

    /// The footers of `ours` and `theirs` hold the same stores with the same manifests: each
    /// manifest's schema and hash, and every column of its data (each chunk's id, entity, byte
    /// offset and sizes, and its time ranges). Fields and columns are compared by name: the
    /// manifest builder gathers a schema's fields in a `HashMap` (`re_sorbet::SchemaBuilder`),
    /// so their order differs between two encodings of one stream.
    fn assert_same_footer(ours: &[u8], theirs: &[u8], what: &str) {
        let (ours, theirs) = (footer(ours), footer(theirs));
        let stores = |f: &RrdFooter| {
            let mut s: Vec<_> = f.manifests.keys().map(|s| format!("{s:?}")).collect();
            s.sort();
            s
        };
        assert_eq!(
            stores(&ours),
            stores(&theirs),
            "{what}: the footers' stores"
        );
        let sorted = |schema: &rerun::external::arrow::datatypes::Schema| {
            let mut fields = schema.fields().to_vec();
            fields.sort();
            fields
        };
        let columns = |batch: &rerun::external::arrow::array::RecordBatch| {
            let mut c: Vec<_> = batch
                .schema()
                .fields()
                .iter()
                .zip(batch.columns())
                .map(|(f, a)| (f.clone(), a.to_data()))
                .collect();
            c.sort_by(|a, b| a.0.cmp(&b.0));
            c
        };
        for (store, m) in &theirs.manifests {
            let o = &ours.manifests[store];
            let w = format!("{what}: {store:?}");
            assert_eq!(
                sorted(&o.sorbet_schema),
                sorted(&m.sorbet_schema),
                "{w}: schema"
            );
            assert_eq!(
                o.sorbet_schema_sha256, m.sorbet_schema_sha256,
                "{w}: schema's hash"
            );
            assert_eq!(o.data.num_rows(), m.data.num_rows(), "{w}: chunks");
            assert_eq!(columns(&o.data), columns(&m.data), "{w}: manifest");
        }
    }

    /// Each store alone: the recording builds its manifest at the end; the blueprint, at its
    /// activation command (early). Encoded on other threads, appended in order, indexed by the
    /// same builder calls: a difference in order, compression, framing or in what a manifest
    /// holds shows here.
    #[test]
    fn each_store_is_written_as_rerun_writes_it() {
        let msgs = messages();
        for kind in [StoreKind::Recording, StoreKind::Blueprint] {
            let one: Vec<LogMsg> = msgs
                .iter()
                .filter(|m| m.store_id().kind() == kind)
                .cloned()
                .collect();
            assert_written_as_rerun_writes(&one, &format!("{kind:?}"));
        }
    }

    /// Both stores, interleaved as the SDK sends them.
    #[test]
    fn a_recording_and_its_blueprint_are_written_as_rerun_writes_them() {
        let msgs = messages();
        let kinds = |k| msgs.iter().filter(|m| m.store_id().kind() == k).count();
        assert!(kinds(StoreKind::Recording) >= 4 && kinds(StoreKind::Blueprint) >= 4);
        assert_written_as_rerun_writes(&msgs, "both stores");
    }

    /// A write that fails (a full disk) is an error of the writer, and of the flush when it
    /// comes before: never a footer reported as written. The limits are set on the data, whose
    /// bytes are fixed (the footer's length is not, see `assert_written_as_rerun_writes`):
    /// before the first message, in the data, and 10 bytes into the footer, which is written
    /// after the last flush, so that only the writer's result can tell.
    #[test]
    fn a_failed_write_is_reported() {
        let msgs = messages();
        let data = rerun_encoder(&msgs, false).len();
        for limit in [0, 1000, data / 2, data + 10] {
            let (_, result) = this_sink(&msgs, limit);
            let e = result.expect_err("a stream that could not be written");
            assert!(e.contains("disk full"), "{limit}: {e}");
        }
    }

    /// The check that now runs after the footer is written (`check_manifests`) is Rerun's own:
    /// it passes the recording's manifest of `messages()` as Rerun's encoder writes it (read
    /// back from its footer), and fails that manifest without the column of the chunks' ids,
    /// which the footer's readers look chunks up by.
    #[test]
    fn a_malformed_manifest_fails_the_check() {
        use rerun::external::arrow::array::RecordBatch;
        let theirs = footer(&rerun_encoder(&messages(), true));
        let m = theirs
            .manifests
            .into_values()
            .find(|m| m.store_id.kind() == StoreKind::Recording)
            .expect("the recording's manifest");
        check_manifests(std::slice::from_ref(&m)).unwrap();
        let schema = m.data.schema();
        let keep: Vec<usize> = (0..schema.fields().len())
            .filter(|&i| schema.field(i).name() != RawRrdManifest::FIELD_CHUNK_ID)
            .collect();
        assert_eq!(keep.len() + 1, schema.fields().len(), "a chunk-id column");
        let broken = RawRrdManifest {
            data: RecordBatch::project(&m.data, &keep).unwrap(),
            ..m
        };
        let e = check_manifests(&[broken]).expect_err("a manifest without chunk ids");
        assert!(e.contains("malformed"), "{e}");
    }
}
