"""Shared fixtures of the vispnmpc tests: the build and source folders (set by ctest) and the runner binary."""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("VISPNMPC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("VISPNMPC_BUILD_DIR", SOURCE_DIR / "build"))


@pytest.fixture
def build_dir():
    return BUILD_DIR


@pytest.fixture
def source_dir():
    return SOURCE_DIR


def header_fields(path, cls):
    """Data members declared (two-space indent) in the class or struct `cls` of a C++ header: the independent list
    of the fields a binding must expose."""
    import re

    text = pathlib.Path(path).read_text()
    start = re.search(r"(class|struct) VISPNMPC_EXPORT %s\b[^;{]*\{" % cls, text).end()
    end = text.index("\n};", start)
    decl = re.compile(r"^  (?:unsigned int|std::vector<double>|[\w:]+)\s+(\w+)(?:\s*(?:=|\{)[^;]*)?;")
    names = []
    for line in text[start:end].splitlines():
        if line.startswith("  static") or line.startswith("  friend"):
            continue
        m = decl.match(line)
        if m:
            names.append(m.group(1))
    return names
