"""Every MCAP file the Rust tests leave in the sample directory, read back by
an independent reader: the Python ``mcap`` package, with each message checked
by ``jsonschema`` against its channel's schema.

The samples are written by ``cargo test`` (``tests/mcap_samples.rs`` and any
other test that logs MCAP) into ``$MONORAIL_MCAP_SAMPLES``, by default
``<repo>/target/mcap-samples``; ``scripts/test.sh`` runs cargo first and sets
the variable. Reference: the MCAP specification (summary, statistics, chunk
and message indexes) and JSON Schema; every check is exact.
"""

import json
import os
from collections import Counter, defaultdict
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import NonSeekingReader, make_reader

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = Path(os.environ.get("MONORAIL_MCAP_SAMPLES") or ROOT / "target" / "mcap-samples")
FILES = sorted(SAMPLES.glob("*.mcap")) if SAMPLES.is_dir() else []


def test_there_are_samples_to_check():
    # Fail loudly: an empty directory must not pass as "all files valid".
    assert FILES, (
        f"no MCAP samples in {SAMPLES}: run `cargo test -p monorail-vbi-verification "
        "--test verification mcap_samples::` first (scripts/test.sh does)"
    )


@pytest.fixture(params=FILES, ids=[f.name for f in FILES])
def mcap_file(request):
    return request.param


def summary_of(path):
    with open(path, "rb") as f:
        return make_reader(f, validate_crcs=True).get_summary()


def check_summary(path):
    """Summary with statistics, and chunk and message indexes."""
    summary = summary_of(path)
    assert summary is not None, "no summary section"
    stats = summary.statistics
    assert stats is not None, "no statistics record"
    assert stats.chunk_count == len(summary.chunk_indexes) > 0
    for ci in summary.chunk_indexes:
        # A message index per channel per chunk, so viewers can seek.
        assert ci.message_index_offsets, f"chunk at {ci.chunk_start_offset} has no message index"
        assert ci.compression in ("zstd", "lz4", "")
    assert stats.channel_count == len(summary.channels)
    assert stats.schema_count == len(summary.schemas)


def check_counts(path):
    """Messages found, indexed and streamed, equal the statistics."""
    stats = summary_of(path).statistics
    indexed = Counter()
    with open(path, "rb") as f:
        for _schema, channel, _message in make_reader(f, validate_crcs=True).iter_messages():
            indexed[channel.id] += 1
    streamed = Counter()
    with open(path, "rb") as f:
        for _schema, channel, _message in NonSeekingReader(f, validate_crcs=True).iter_messages():
            streamed[channel.id] += 1
    assert dict(indexed) == stats.channel_message_counts
    assert dict(streamed) == stats.channel_message_counts
    assert sum(indexed.values()) == stats.message_count


def check_messages(path):
    """Every message is JSON, valid against its channel's JSON Schema."""
    validators = {}
    checked = 0
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            assert channel.message_encoding == "json", channel.topic
            assert schema is not None and schema.encoding == "jsonschema", channel.topic
            v = validators.get(schema.id)
            if v is None:
                doc = json.loads(schema.data)
                cls = jsonschema.validators.validator_for(doc, default=jsonschema.Draft202012Validator)
                cls.check_schema(doc)
                v = validators[schema.id] = (cls(doc), "t_s" in doc.get("properties", {}))
            validator, flat = v
            msg = json.loads(message.data)
            errors = sorted(validator.iter_errors(msg), key=str)
            assert not errors, f"{channel.topic} at {message.log_time} ns: {errors[0].message}"
            if flat:
                # t_s is log_time in seconds, correctly rounded on both sides.
                assert msg["t_s"] == message.log_time / 1e9, channel.topic
            checked += 1
    assert checked > 0


def check_times(path):
    """log_time = publish_time, non-decreasing per channel in file order."""
    last = defaultdict(int)
    first, final = None, None
    with open(path, "rb") as f:
        # File order, as a streaming reader sees it.
        for _schema, channel, message in NonSeekingReader(f).iter_messages(log_time_order=False):
            assert message.log_time == message.publish_time, channel.topic
            assert message.log_time >= last[channel.id], f"{channel.topic}: time went back"
            last[channel.id] = message.log_time
            first = message.log_time if first is None else min(first, message.log_time)
            final = message.log_time if final is None else max(final, message.log_time)
    stats = summary_of(path).statistics
    assert (stats.message_start_time, stats.message_end_time) == (first, final)


def check_case(path):
    """The resolved case as metadata and as a TOML attachment."""
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        attachments = list(reader.iter_attachments())
    assert "case" in metadata and metadata["case"], "no resolved case"
    run = metadata.get("monorail-vbi")
    assert run and run["tool_version"] and len(run["input_hash"]) == 64
    toml_files = [a for a in attachments if a.name == "case.toml"]
    assert len(toml_files) == 1
    assert toml_files[0].media_type == "application/toml"
    try:
        import tomllib
    except ImportError:  # Python < 3.11: the bytes are checked by the Rust test
        return
    assert tomllib.loads(toml_files[0].data.decode("utf-8"))


CHECKS = [check_summary, check_counts, check_messages, check_times, check_case]


@pytest.mark.parametrize("check", CHECKS, ids=[c.__name__ for c in CHECKS])
def test_sample(mcap_file, check):
    check(mcap_file)


# The checks themselves must be able to fail: small files written with the
# Python mcap writer, one good and each broken in one way.

FLAT_SCHEMA = {
    "type": "object",
    "properties": {"t_s": {"type": "number"}, "x_m": {"type": "number"}},
    "required": ["t_s", "x_m"],
    "additionalProperties": False,
}


def write_fixture(path, x=1.0, times=(0, 1_000_000), metadata=True, message_index=True):
    from mcap.writer import CompressionType, IndexType, Writer

    with open(path, "wb") as f:
        w = Writer(
            f,
            chunk_size=64,
            compression=CompressionType.NONE,
            index_types=IndexType.ALL if message_index else IndexType.ALL & ~IndexType.MESSAGE,
        )
        w.start()
        sid = w.register_schema("test.Flat", "jsonschema", json.dumps(FLAT_SCHEMA).encode())
        cid = w.register_channel("/flat", "json", sid)
        for t in times:
            data = json.dumps({"t_s": t / 1e9, "x_m": x}).encode()
            w.add_message(cid, log_time=t, data=data, publish_time=t)
        if metadata:
            w.add_metadata("case", {"a": "1"})
            w.add_metadata("monorail-vbi", {"tool_version": "0", "input_hash": "0" * 64})
        w.add_attachment(0, 0, "case.toml", "application/toml", b"a = 1\n")
        w.finish()
    return path


def test_self_test_good_fixture_passes(tmp_path):
    path = write_fixture(tmp_path / "good.mcap")
    for check in CHECKS:
        check(path)


@pytest.mark.parametrize(
    "broken, check, match",
    [
        ({"x": "1.0"}, check_messages, "is not of type 'number'"),
        ({"times": (5, 4)}, check_times, "time went back"),
        ({"metadata": False}, check_case, "no resolved case"),
        ({"message_index": False}, check_summary, "has no message index"),
    ],
    ids=["string-value", "time-back", "no-metadata", "no-message-index"],
)
def test_self_test_broken_fixture_fails(tmp_path, broken, check, match):
    path = write_fixture(tmp_path / "bad.mcap", **broken)
    with pytest.raises(AssertionError, match=match):
        check(path)
