"""Reading user files: every hostile input is one InputError naming file and key."""

from __future__ import annotations

import os
import time

import pytest

from dehb_io import (
    MAX_INPUT_BYTES,
    MAX_SHOWN,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
    InputError,
    read_json,
    read_text,
    read_yaml,
    require_number,
    shown,
)


def _yaml(tmp_path, text, name="f.yaml"):
    f = tmp_path / name
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    return f


def test_exponent_floats_without_a_dot_are_floats(tmp_path):
    assert read_yaml(_yaml(tmp_path, "a: 1e-6\nb: 3.0e4\nc: 5\n")) == {"a": 1e-6, "b": 3e4,
                                                                      "c": 5}


@pytest.mark.parametrize("text, value", [
    ("1:30", "1:30"), ("036", "036"), ("1_0", "1_0"), ("on", "on"), ("yes", "yes"),
    ("00", "00"), ("true", True), ("False", False), ("0", 0), ("-12", -12), ("+3", 3),
    (".5", 0.5), ("1.", 1.0), ("-2.5e3", -2500.0)])
def test_scalars_are_read_as_yaml_1_2_core_says(tmp_path, text, value):
    # YAML 1.1 read 1:30 as 90 (base 60), 036 as 30 (octal), 1_0 as 10 and on as true: a
    # scenario with `initial_speed_kmh: 1:30` ran at 90 km/h
    got = read_yaml(_yaml(tmp_path, f"a: {text}\n"))["a"]
    assert got == value and type(got) is type(value)


def test_a_sexagesimal_speed_is_refused_naming_the_key(tmp_path):
    from scenarios.schema import load_scenario

    f = _yaml(tmp_path, "base: emergency_130\ninitial_speed_kmh: 1:30\n", "s.yaml")
    with pytest.raises(InputError) as exc:
        load_scenario(f)
    assert exc.value.key == "initial_speed_kmh" and "1:30" in exc.value.message


def test_duplicate_key_is_named_by_its_path_and_both_lines(tmp_path):
    f = _yaml(tmp_path, "driver:\n  p_demand_bar: 150\n  p_demand_bar: 10\n")
    with pytest.raises(InputError) as exc:
        read_yaml(f)
    assert exc.value.key == "driver.p_demand_bar" and exc.value.source == str(f)
    assert "line 2" in exc.value.message and "line 3" in exc.value.message


def test_duplicate_key_inside_a_list_names_the_index(tmp_path):
    f = _yaml(tmp_path, "road:\n  segments:\n    - {mu_left: 1, mu_left: 2}\n")
    with pytest.raises(InputError) as exc:
        read_yaml(f)
    assert exc.value.key == "road.segments[0].mu_left"


def test_merge_keys_override_without_being_duplicates(tmp_path):
    f = _yaml(tmp_path, "base: &b {x: 1, y: 2}\nc:\n  <<: *b\n  x: 3\n")
    assert read_yaml(f)["c"] == {"x": 3, "y": 2}


def test_alias_bomb_is_refused_in_milliseconds(tmp_path):
    # nine levels of ten aliases: 10^9 leaves from a 600-byte file
    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]")
    lines.append("bomb: [" + ", ".join(["*l8"] * 10) + "]")
    f = _yaml(tmp_path, "\n".join(lines) + "\n")
    t0 = time.perf_counter()
    with pytest.raises(InputError) as exc:
        read_yaml(f)
    assert time.perf_counter() - t0 < 1.0
    assert exc.value.key == "l4" and str(MAX_YAML_NODES) in exc.value.message


def test_a_large_file_without_aliases_is_bounded_by_its_size_only(tmp_path):
    n = MAX_YAML_NODES // 5          # 25 000 mappings of three: 175 000 values, ~0.9 MB
    f = _yaml(tmp_path, "a:\n" + "".join(f"  - {{x: {i}, y: {i}, z: {i}}}\n" for i in range(n)))
    assert len(read_yaml(f)["a"]) == n


def test_a_few_aliases_below_the_bound_are_accepted(tmp_path):
    f = _yaml(tmp_path, "a: &a {mu: 0.5}\nb: *a\nc: [*a, *a]\n")
    assert read_yaml(f)["c"] == [{"mu": 0.5}, {"mu": 0.5}]


def test_recursive_alias_is_refused(tmp_path):
    with pytest.raises(InputError, match="recursive"):
        read_yaml(_yaml(tmp_path, "a: &a [1, *a]\n"))


@pytest.mark.parametrize("text", ["a: " + "[" * 3000 + "]" * 3000 + "\n",
                                  "a: " + "[" * (MAX_YAML_DEPTH + 1) + "]" * (MAX_YAML_DEPTH + 1)])
def test_deep_nesting_is_one_error_not_a_recursion_error(tmp_path, text):
    with pytest.raises(InputError) as exc:
        read_yaml(_yaml(tmp_path, text))
    assert len(str(exc.value)) < 300


def test_nesting_up_to_the_limit_is_read(tmp_path):
    n = MAX_YAML_DEPTH
    assert read_yaml(_yaml(tmp_path, "[" * n + "]" * n))


def test_oversized_file_is_refused_before_it_is_parsed(tmp_path):
    f = _yaml(tmp_path, "a: [" + "1, " * (MAX_INPUT_BYTES // 3) + "1]\n")
    with pytest.raises(InputError, match="larger than"):
        read_yaml(f)


@pytest.mark.parametrize("make, needle", [
    (lambda d: d, "is a folder"),
    (lambda d: d / "missing.yaml", "no such file"),
    (lambda d: os.symlink(d / "nowhere", d / "dangling.yaml") or d / "dangling.yaml",
     "broken symlink"),
    (lambda d: os.mkfifo(d / "fifo.yaml") or d / "fifo.yaml", "not a regular file"),
    (lambda d: "/dev/zero", "not a regular file"),
])
def test_what_is_not_a_readable_file_is_one_line(tmp_path, make, needle):
    with pytest.raises(InputError) as exc:
        read_yaml(make(tmp_path))
    assert needle in exc.value.message


def test_binary_and_nul_files_are_refused(tmp_path):
    with pytest.raises(InputError, match="UTF-8"):
        read_yaml(_yaml(tmp_path, b"a: \xff\xfe\n"))
    with pytest.raises(InputError, match="NUL"):
        read_text(_yaml(tmp_path, b"a: 1\x00\n"))


def test_python_tags_are_malformed_yaml_not_code(tmp_path):
    with pytest.raises(InputError, match="malformed YAML") as exc:
        read_yaml(_yaml(tmp_path, "a: !!python/object/apply:os.system [echo hi]\n"))
    assert exc.value.key == "line 1"


def test_a_symlink_to_another_file_never_prints_its_content(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("root:x:0:0:root:/root:/bin/bash\nPASSWORD = hunter2\n")
    link = tmp_path / "scenario.yaml"
    link.symlink_to(secret)
    from scenarios.schema import load_scenario
    from vehicle.tir import read_tir

    tir = tmp_path / "tyre.tir"
    tir.symlink_to(secret)
    for load, f in ((load_scenario, link), (read_tir, tir)):
        with pytest.raises(InputError) as exc:
            load(f)
        assert "root:x" not in str(exc.value) and "hunter2" not in str(exc.value)


def test_values_in_errors_are_cut_to_60_characters():
    assert len(shown("x" * 10_000)) == MAX_SHOWN
    bomb = [[list(range(1000))] * 1000] * 1000        # 10^9 leaves, shared
    t0 = time.perf_counter()
    assert len(shown(bomb)) <= MAX_SHOWN and time.perf_counter() - t0 < 0.1
    with pytest.raises(InputError) as exc:
        require_number("y" * 5000, "f.yaml", "k")
    assert len(str(exc.value)) < 120


def test_error_lines_are_one_line_whatever_the_message():
    err = InputError("f.yaml", "k", "two\nlines\r\nand more")
    assert "\n" not in str(err) and "\r" not in str(err)
    assert "\\n" in str(InputError("a\nb.yaml", None, "x"))    # the path is escaped


def test_json_without_nan_tokens_and_nested_too_deep(tmp_path):
    f = tmp_path / "s.json"
    f.write_text('{"a": NaN}')
    with pytest.raises(InputError, match="NaN"):
        read_json(f)
    f.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(InputError, match="nested"):
        read_json(f)
    f.write_text('{"a": [1,\n 2,,]}')
    with pytest.raises(InputError) as exc:
        read_json(f)
    assert exc.value.key == "line 2"


def test_a_parsed_file_is_reused_as_a_copy_and_parsed_again_when_edited(tmp_path):
    from dehb_io import read_yaml

    f = tmp_path / "p.yaml"
    f.write_text("a: {b: 1}\n")
    first = read_yaml(f)
    first["a"]["b"] = 99                      # the caller's copy, not the cached parse
    assert read_yaml(f) == {"a": {"b": 1}}
    f.write_text("a: {b: 2}\n")               # same size, maybe the same mtime tick
    assert read_yaml(f) == {"a": {"b": 2}}
