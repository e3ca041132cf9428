"""``tiltwing bag info``: summary of a bag (topics, types, counts, duration, size, compression).

A bag is given as its rosbag2 folder (metadata.yaml and one MCAP file) or as the MCAP file itself;
:func:`mcap_path` finds the file of a folder (every ``tiltwing bag`` verb and ``tiltwing plot``
take either).

Reads only the file's summary section through mcap's seeking reader (fast for large files). A
file that is missing, not MCAP, truncated (e.g. after SIGKILL) or corrupt raises :class:`BagError`
with a one-line message that suggests ``tiltwing bag repair``. No rclpy import here.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import sys
from dataclasses import dataclass, field

__all__ = ["BagError", "BagSummary", "TopicInfo", "read_summary", "format_summary", "main", "mcap_path"]


class BagError(Exception):
    """A bag cannot be read; the message is one line, fit for the user."""


def repair_hint(path: str) -> str:
    return f"run `tiltwing bag repair {path}` to recover the messages written so far"


def mcap_path(path: str | os.PathLike) -> str:
    """The MCAP file of a bag: ``path`` itself if it is a file; for a bag folder the file its
    metadata.yaml names (relative_file_paths; one file per bag), or without metadata.yaml (the
    recorder was killed) its only ``.mcap`` file. Raises BagError naming what is missing."""
    import yaml

    path = os.fspath(path)
    if not os.path.isdir(path):
        return path
    meta = os.path.join(path, "metadata.yaml")
    if os.path.isfile(meta):
        try:
            with open(meta, encoding="utf-8") as fh:
                info = yaml.safe_load(fh)["rosbag2_bagfile_information"]
            files = [os.path.join(path, os.path.basename(f)) for f in info["relative_file_paths"]]
        except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
            raise BagError(f"{meta}: not a rosbag2 metadata file ({type(exc).__name__}: {exc})") from None
        mcaps = [f for f in files if f.endswith(".mcap")]
        if not mcaps:
            raise BagError(f"{path}: metadata.yaml names no MCAP file (storage {info.get('storage_identifier', '?')})")
        if not os.path.isfile(mcaps[0]):
            raise BagError(f"{path}: metadata.yaml names {os.path.basename(mcaps[0])}, which is missing")
        return mcaps[0]
    cands = sorted(f for f in os.listdir(path) if f.endswith(".mcap"))
    if not cands:
        raise BagError(f"{path}: folder holds no .mcap file (not a bag)")
    if len(cands) > 1:
        raise BagError(f"{path}: no metadata.yaml and several .mcap files ({', '.join(cands)}); give the file")
    return os.path.join(path, cands[0])


@dataclass
class TopicInfo:
    topic: str
    type_name: str
    count: int
    message_encoding: str = "cdr"
    metadata: dict = field(default_factory=dict)


@dataclass
class BagSummary:
    """What the summary section of an MCAP file says; times in ns since the epoch."""

    path: str
    size_bytes: int
    profile: str
    library: str
    compression: list
    chunk_count: int
    message_count: int
    start_ns: int
    end_ns: int
    topics: list
    metadata: dict
    metadata_file: str = ""  # the bag folder's metadata.yaml ('' if none)

    @property
    def duration_s(self) -> float:
        return max(0, self.end_ns - self.start_ns) * 1e-9


def _open_error(path: str, exc: BaseException, hint_path: str | None = None) -> BagError:
    detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return BagError(
        f"{path}: not a complete MCAP file (truncated or corrupt: {detail}); " + repair_hint(hint_path or path)
    )


def read_summary(path: str | os.PathLike, with_metadata: bool = True) -> BagSummary:
    """The summary of a finished, indexed MCAP file; raises BagError otherwise."""
    from mcap.reader import make_reader

    given = os.fspath(path)
    path = mcap_path(given)
    hint_path = given
    try:
        fh = open(path, "rb")  # noqa: SIM115 - closed below
    except OSError as exc:
        raise BagError(f"{path}: cannot open: {exc.strerror}") from None
    try:
        size = os.fstat(fh.fileno()).st_size
        if size == 0:
            raise BagError(f"{path}: empty file (the recorder was killed before its first flush)")
        try:
            reader = make_reader(fh)
            header = reader.get_header()
            summary = reader.get_summary()
            if summary is None:
                raise BagError(f"{path}: MCAP file without a summary section; " + repair_hint(hint_path))
            metadata = {}
            if with_metadata:
                for rec in reader.iter_metadata():
                    metadata[rec.name] = dict(rec.metadata)
        except BagError:
            raise
        except Exception as exc:  # noqa: BLE001 - any reader failure means a damaged file
            raise _open_error(path, exc, hint_path) from None
    finally:
        fh.close()
    stats = summary.statistics
    counts = dict(stats.channel_message_counts) if stats else {}
    topics = []
    for cid, ch in sorted(summary.channels.items()):
        schema = summary.schemas.get(ch.schema_id)
        topics.append(
            TopicInfo(
                ch.topic, schema.name if schema else "?", counts.get(cid, 0), ch.message_encoding, dict(ch.metadata)
            )
        )
    compression = sorted({ci.compression or "none" for ci in summary.chunk_indexes})
    return BagSummary(
        path=path,
        size_bytes=size,
        profile=header.profile,
        library=header.library,
        compression=compression or ["none"],
        chunk_count=len(summary.chunk_indexes),
        message_count=stats.message_count if stats else sum(counts.values()),
        start_ns=stats.message_start_time if stats else 0,
        end_ns=stats.message_end_time if stats else 0,
        topics=topics,
        metadata=metadata,
        metadata_file=_metadata_file(path),
    )


def _metadata_file(mcap: str) -> str:
    cand = os.path.join(os.path.dirname(os.path.abspath(mcap)), "metadata.yaml")
    return cand if os.path.isfile(cand) else ""


def _stamp(ns: int) -> str:
    t = _dt.datetime.fromtimestamp(ns * 1e-9, tz=_dt.UTC)
    return f"{t.strftime('%Y-%m-%d %H:%M:%S.%f')[:-3]} UTC ({ns * 1e-9:.9f})"


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"  # pragma: no cover


def format_summary(s: BagSummary, verbose: bool = False) -> str:
    """Human-readable summary, in the spirit of ``ros2 bag info``; ``verbose`` adds each topic's
    recorded QoS and type hash and the keys of every metadata record."""
    lines = [
        f"Files:             {s.path}",
        f"Bag metadata:      {s.metadata_file or 'none (no metadata.yaml beside the file)'}",
        f"Bag size:          {_size(s.size_bytes)}",
        f"Storage id:        mcap (profile {s.profile or 'none'}, written by {s.library or '?'})",
        f"Duration:          {s.duration_s:.3f} s",
        f"Start:             {_stamp(s.start_ns) if s.message_count else '-'}",
        f"End:               {_stamp(s.end_ns) if s.message_count else '-'}",
        f"Messages:          {s.message_count}",
        f"Chunks:            {s.chunk_count} ({', '.join(s.compression)} compression)",
        f"Topics:            {len(s.topics)}",
    ]
    if s.topics:
        wt = max(len(t.topic) for t in s.topics)
        wy = max(len(t.type_name) for t in s.topics)
        for t in s.topics:
            rate = t.count / s.duration_s if s.duration_s > 0 else 0.0
            lines.append(
                f"  {t.topic:<{wt}}  {t.type_name:<{wy}}  {t.count:>8} msgs  {rate:8.1f} Hz  {t.message_encoding}"
            )
            if verbose:
                qos = _qos_brief(t.metadata.get("offered_qos_profiles", ""))
                lines.append(f"      offered QoS: {qos}; type hash: {t.metadata.get('topic_type_hash') or '?'}")
    if s.metadata:
        lines.append(f"Metadata:          {', '.join(sorted(s.metadata))}")
        ver = s.metadata.get("tiltwing_version", {})
        if ver.get("git_describe"):
            lines.append(f"Software version:  {ver['git_describe']}")
        if verbose:
            for name, rec in sorted(s.metadata.items()):
                lines.append(
                    f"  {name}: "
                    + ", ".join(f"{k} ({len(v)} chars)" if len(v) > 60 else f"{k}={v}" for k, v in rec.items())
                )
    return "\n".join(lines)


def _qos_brief(text: str) -> str:
    import yaml

    try:
        profiles = yaml.safe_load(text) if text else []
    except yaml.YAMLError:
        return "unreadable"
    if not isinstance(profiles, list) or not profiles:
        return "unknown"
    return "; ".join(
        f"{p.get('reliability', '?')}, {p.get('durability', '?')}" for p in profiles if isinstance(p, dict)
    )


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    p = parser or argparse.ArgumentParser(
        prog="tiltwing bag info", description="Summarise a bag (folder or MCAP file)."
    )
    p.add_argument("bag", help="bag folder (metadata.yaml + MCAP file) or MCAP file")
    p.add_argument(
        "-v", "--verbose", action="store_true", help="also each topic's QoS and type hash, and the metadata records"
    )
    return p


def run(args: argparse.Namespace) -> int:
    try:
        print(format_summary(read_summary(args.bag), verbose=args.verbose))
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    return run(build_parser().parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
