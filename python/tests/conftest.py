"""Shared fixtures: the repository's scenes, and small variants of them that run in seconds."""

import pathlib

import pytest

import swarmseg

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


@pytest.fixture
def scenes():
    return SCENES


def scene(name: str, **edits) -> swarmseg.Scene:
    """A shipped scene with dotted-key edits."""
    s = swarmseg.Scene.load(SCENES / name)
    return s.edit(edits) if edits else s
