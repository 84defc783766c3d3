import os
import pathlib

import pytest

import spatialpin as sp

# Small template search keeps the suite quick; every option is still the pipeline's own.
FAST = {"icosphere_level": 1, "threads": 2}


@pytest.fixture(scope="session")
def synth_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("synth") / "data"
    sp.synth(out, 2, 7, min_objects=3, max_objects=3, width=320, height=240)
    return out


@pytest.fixture(scope="session")
def frame_dir(synth_dir):
    return synth_dir / "scene_0000"


@pytest.fixture(scope="session")
def scene(frame_dir):
    return sp.reconstruct(sp.Frame.load(frame_dir), **FAST)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SPATIALPIN_CLI")
    if not path or not pathlib.Path(path).exists():
        pytest.skip("SPATIALPIN_CLI is not set to the built spatialpin binary")
    return path
