"""``tiltwing bag repair``: rewrite a truncated or unindexed bag into a complete indexed bag folder.

A recorder killed with SIGKILL leaves every record up to its last flush intact but no summary,
index or footer, and seeking readers (mcap ``make_reader``, rosbags) reject such a file. mcap's
``StreamReader`` reads the records in file order; this module copies every intact schema,
channel, message, metadata and attachment record up to the first damaged one into a new bag
folder (same profile, ids remapped, zstd chunks, full summary) with a fresh ``rosbag2`` metadata
record and ``metadata.yaml`` that describe the copy. The source (a bag folder or an MCAP file) is
never modified. The copy of ``runs/x/bag`` is ``runs/x/bag_repaired`` (``-o NAME`` names it,
laid out as the recorder's ``-o``: ``NAME/NAME_0.mcap``). No rclpy import here.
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

from .bag_info import BagError, mcap_path
from .mcap_writer import COMPRESSIONS, TopicStats, bag_folder, rosbag2_metadata_yaml, write_metadata_file

__all__ = ["RepairResult", "repair", "default_output", "main"]


@dataclass
class RepairResult:
    """What a repair recovered."""

    output: str  # the repaired bag folder
    messages: int = 0
    counts: dict = field(default_factory=dict)  # topic -> messages recovered
    complete: bool = False  # the source already ended with a footer
    stop_reason: str = ""  # why reading stopped early ('' if it did not)
    last_log_time_ns: int = 0
    mcap: str = ""  # its MCAP file


def default_output(path: str) -> str:
    """The repaired bag folder beside the source bag: ``runs/x/bag`` (a bag folder), its file
    ``runs/x/bag/bag_0.mcap`` and a lone ``runs/x/bag.mcap`` all give ``runs/x/bag_repaired``."""
    stem = os.fspath(path).rstrip(os.sep)
    parent = os.path.dirname(os.path.abspath(stem))
    if os.path.isfile(stem) and (
        os.path.basename(stem).startswith(os.path.basename(parent) + "_")
        or os.path.isfile(os.path.join(parent, "metadata.yaml"))
    ):
        stem = os.path.dirname(stem) or parent  # the file of a bag folder: the folder
    stem = stem[:-5] if stem.endswith(".mcap") else stem
    return stem + "_repaired"


def repair(
    src: str | os.PathLike, dst: str | os.PathLike | None = None, compression: str = "zstd", overwrite: bool = False
) -> RepairResult:
    """Copy every intact record of the bag ``src`` (folder or MCAP file) into a complete,
    indexed bag folder ``dst`` (default :func:`default_output`) with its metadata.yaml.

    Raises BagError when ``src`` cannot be read at all or ``dst`` exists (unless ``overwrite``).
    """
    src = os.fspath(src)
    folder, dst_file = bag_folder(os.fspath(dst) if dst is not None else default_output(src))
    src = mcap_path(src)
    if os.path.abspath(os.path.dirname(os.path.abspath(src))) == os.path.abspath(folder):
        raise BagError(f"{folder}: the repaired bag must not replace the original")
    try:
        fin = open(src, "rb")  # noqa: SIM115
    except OSError as exc:
        raise BagError(f"{src}: cannot open: {exc.strerror}") from None
    if os.path.isdir(folder) and os.listdir(folder) and not overwrite:
        fin.close()
        raise BagError(f"{folder}: exists already (choose another output with -o)")
    os.makedirs(folder, exist_ok=True)
    try:
        fout = open(dst_file, "wb" if overwrite else "xb")  # noqa: SIM115
    except OSError as exc:
        fin.close()
        raise BagError(f"{dst_file}: cannot write: {exc.strerror}") from None
    dst = dst_file
    result = RepairResult(output=folder, mcap=dst_file)
    writer = Writer(fout, compression=COMPRESSIONS[compression])
    started = False
    schema_ids: dict[int, int] = {}
    schema_names: dict[int, str] = {}
    channels: dict[int, tuple[int, TopicStats]] = {}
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
                        cid = writer.register_channel(rec.topic, rec.message_encoding, new_schema, dict(rec.metadata))
                        channels[rec.id] = (cid, _topic_stats(rec, cid, schema_names.get(rec.schema_id, "")))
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
                    if rec.name != "rosbag2":  # the source's describes the source: a new one below
                        writer.add_metadata(rec.name, dict(rec.metadata))
                elif isinstance(rec, Attachment):
                    writer.add_attachment(rec.create_time, rec.log_time, rec.name, rec.media_type, rec.data)
                elif isinstance(rec, Footer):
                    result.complete = True
        except BagError:
            raise
        except Exception as exc:  # noqa: BLE001 - the cut: stop at the first damaged record
            result.stop_reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if not started:
            raise BagError(
                f"{src}: not an MCAP file or empty (nothing to recover"
                + (f": {result.stop_reason})" if result.stop_reason else ")")
            )
        stats = [s for _, s in channels.values()]
        meta = rosbag2_metadata_yaml(stats, start_ns or 0, end_ns or 0, os.path.basename(dst))
        writer.add_metadata(
            "rosbag2", {"serialized_metadata": meta, "ROS_DISTRO": os.environ.get("ROS_DISTRO", "jazzy")}
        )
        writer.finish()
        fout.flush()
        os.fsync(fout.fileno())
    except BaseException:
        fout.close()
        os.unlink(dst)
        if not os.listdir(folder):
            os.rmdir(folder)
        raise
    finally:
        fin.close()
    fout.close()
    write_metadata_file(folder, meta)
    result.counts = {s.topic: s.count for _, s in channels.values()}
    result.last_log_time_ns = end_ns or 0
    return result


def _topic_stats(ch: Channel, cid: int, type_name: str) -> TopicStats:
    qos = ch.metadata.get("offered_qos_profiles", "")
    try:
        profiles = yaml.safe_load(qos) if qos else []
    except yaml.YAMLError:
        profiles = []
    return TopicStats(
        ch.topic, type_name, cid, profiles if isinstance(profiles, list) else [], ch.metadata.get("topic_type_hash", "")
    )


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    p = parser or argparse.ArgumentParser(prog="tiltwing bag repair")
    p.description = (
        "Rewrite a truncated bag (e.g. from a killed recorder) into a complete, indexed "
        "bag folder (metadata.yaml + MCAP file) holding every intact message. The "
        "original is left untouched."
    )
    p.add_argument("bag", help="damaged bag: its folder or its MCAP file")
    p.add_argument(
        "-o",
        "--output",
        help="repaired bag folder NAME, written as NAME/NAME_0.mcap and "
        "NAME/metadata.yaml (default: <bag>_repaired beside the original)",
    )
    p.add_argument("--compression", choices=sorted(COMPRESSIONS), default="zstd")
    p.add_argument("--force", action="store_true", help="overwrite the output if it exists")
    return p


def run(args: argparse.Namespace) -> int:
    try:
        res = repair(args.bag, args.output, args.compression, overwrite=args.force)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    state = (
        "the source was complete"
        if res.complete
        else f"reading stopped at the damaged end ({res.stop_reason or 'end of file'})"
    )
    print(
        f"wrote bag {res.output} ({os.path.basename(res.mcap)}, metadata.yaml): {res.messages} messages on {len(res.counts)} topics; {state}"
    )
    for topic, n in sorted(res.counts.items()):
        print(f"  {topic}: {n}")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run(build_parser().parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
