"""Every bundled graph's output, for every profile, target and scene, matches the recorded bytes."""

from __future__ import annotations

import json

import pytest
from output_hashes import MANIFEST, builds, hashes

RECORDED = json.loads(MANIFEST.read_text())


def test_manifest_covers_every_build():
    assert sorted(RECORDED) == sorted(key for key, _ in builds())


@pytest.mark.parametrize(("key", "args"), builds(), ids=[key for key, _ in builds()])
def test_output_is_byte_identical_to_the_recorded_main(key, args):
    assert hashes(args) == RECORDED[key]
