"""``tiltwing bag repair``: rewrite a truncated or unindexed MCAP file into a complete indexed one.

A recorder killed with SIGKILL leaves every record up to its last flush intact but no summary,
index or footer, and seeking readers (mcap ``make_reader``, rosbags) reject such a file. mcap's
``StreamReader`` reads the records in file order; this module copies every intact schema,
channel, message, metadata and attachment record up to the first damaged one into a new file
(same profile, ids remapped, zstd chunks, full summary), and adds the ``rosbag2`` metadata record
if the source had none. The source file is never modified. No rclpy import here.
"""
from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, field

import yaml
from mcap.records import Attachment, Channel, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from .bag_info import BagError
from .mcap_writer import COMPRESSIONS, TopicStats, rosbag2_metadata_yaml

__all__ = ["RepairResult", "repair", "default_output", "main"]


@dataclass
class RepairResult:
    """What a repair recovered."""

    output: str
    messages: int = 0
    counts: dict = field(default_factory=dict)   # topic -> messages recovered
    complete: bool = False                        # the source already ended with a footer
    stop_reason: str = ""                         # why reading stopped early ('' if it did not)
    last_log_time_ns: int = 0


def default_output(path: str) -> str:
    stem = path[:-5] if path.endswith(".mcap") else path
    return stem + ".repaired.mcap"


def repair(src: str | os.PathLike, dst: str | os.PathLike | None = None,
           compression: str = "zstd", overwrite: bool = False) -> RepairResult:
    """Copy every intact record of ``src`` into a complete, indexed MCAP file ``dst``.

    Raises BagError when ``src`` cannot be read at all or ``dst`` exists (unless ``overwrite``).
    """
    src = os.fspath(src)
    dst = os.fspath(dst) if dst is not None else default_output(src)
    if os.path.abspath(src) == os.path.abspath(dst):
        raise BagError(f"{dst}: the repaired file must not replace the original")
    try:
        fin = open(src, "rb")  # noqa: SIM115
    except OSError as exc:
        raise BagError(f"{src}: cannot open: {exc.strerror}") from None
    try:
        fout = open(dst, "wb" if overwrite else "xb")  # noqa: SIM115
    except FileExistsError:
        fin.close()
        raise BagError(f"{dst}: exists already (choose another output with -o)") from None
    result = RepairResult(output=dst)
    writer = Writer(fout, compression=COMPRESSIONS[compression])
    started = False
    schema_ids: dict[int, int] = {}
    schema_names: dict[int, str] = {}
    channels: dict[int, tuple[int, TopicStats]] = {}
    have_rosbag2 = False
    start_ns = end_ns = None
    try:
        try:
            for rec in StreamReader(fin, record_size_limit=1 << 31).records:
                if isinstance(rec, Header):
                    writer.start(profile=rec.profile, library=rec.library)
                    started = True
                elif not started:
                    raise BagError(f"{src}: no MCAP header record; not an MCAP file")
                elif isinstance(rec, Schema):
                    if rec.id not in schema_ids:
                        schema_ids[rec.id] = writer.register_schema(rec.name, rec.encoding, rec.data)
                        schema_names[rec.id] = rec.name
                elif isinstance(rec, Channel):
                    if rec.id not in channels:
                        new_schema = schema_ids.get(rec.schema_id, 0)
                        cid = writer.register_channel(rec.topic, rec.message_encoding, new_schema,
                                                      dict(rec.metadata))
                        channels[rec.id] = (cid, _topic_stats(rec, cid,
                                                              schema_names.get(rec.schema_id, "")))
                elif isinstance(rec, Message):
                    entry = channels.get(rec.channel_id)
                    if entry is None:
                        continue
                    cid, stats = entry
                    writer.add_message(cid, rec.log_time, rec.data, rec.publish_time, rec.sequence)
                    stats.count += 1
                    result.messages += 1
                    start_ns = rec.log_time if start_ns is None else min(start_ns, rec.log_time)
                    end_ns = rec.log_time if end_ns is None else max(end_ns, rec.log_time)
                elif isinstance(rec, Metadata):
                    have_rosbag2 |= rec.name == "rosbag2"
                    writer.add_metadata(rec.name, dict(rec.metadata))
                elif isinstance(rec, Attachment):
                    writer.add_attachment(rec.create_time, rec.log_time, rec.name, rec.media_type,
                                          rec.data)
                elif isinstance(rec, Footer):
                    result.complete = True
        except BagError:
            raise
        except Exception as exc:  # noqa: BLE001 - the cut: stop at the first damaged record
            result.stop_reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if not started:
            raise BagError(f"{src}: not an MCAP file or empty (nothing to recover"
                           + (f": {result.stop_reason})" if result.stop_reason else ")"))
        if not have_rosbag2:
            stats = [s for _, s in channels.values()]
            meta = rosbag2_metadata_yaml(stats, start_ns or 0, end_ns or 0, os.path.basename(dst))
            writer.add_metadata("rosbag2", {"serialized_metadata": meta,
                                            "ROS_DISTRO": os.environ.get("ROS_DISTRO", "jazzy")})
        writer.finish()
        fout.flush()
        os.fsync(fout.fileno())
    except BaseException:
        fout.close()
        os.unlink(dst)
        raise
    finally:
        fin.close()
    fout.close()
    result.counts = {s.topic: s.count for _, s in channels.values()}
    result.last_log_time_ns = end_ns or 0
    return result


def _topic_stats(ch: Channel, cid: int, type_name: str) -> TopicStats:
    qos = ch.metadata.get("offered_qos_profiles", "")
    try:
        profiles = yaml.safe_load(qos) if qos else []
    except yaml.YAMLError:
        profiles = []
    return TopicStats(ch.topic, type_name, cid, profiles if isinstance(profiles, list) else [],
                      ch.metadata.get("topic_type_hash", ""))


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    p = parser or argparse.ArgumentParser(prog="tiltwing bag repair")
    p.description = ("Rewrite a truncated MCAP file (e.g. from a killed recorder) into a complete, "
                     "indexed one holding every intact message. The original is left untouched.")
    p.add_argument("bag", help="damaged MCAP file")
    p.add_argument("-o", "--output", help="repaired file (default: <bag>.repaired.mcap)")
    p.add_argument("--compression", choices=sorted(COMPRESSIONS), default="zstd")
    p.add_argument("--force", action="store_true", help="overwrite the output if it exists")
    return p


def run(args: argparse.Namespace) -> int:
    try:
        res = repair(args.bag, args.output, args.compression, overwrite=args.force)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    state = ("the source was complete" if res.complete else
             f"reading stopped at the damaged end ({res.stop_reason or 'end of file'})")
    print(f"wrote {res.output}: {res.messages} messages on {len(res.counts)} topics; {state}")
    for topic, n in sorted(res.counts.items()):
        print(f"  {topic}: {n}")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run(build_parser().parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
