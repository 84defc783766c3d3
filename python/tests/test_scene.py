import logging
import signal

import numpy as np
import pytest

import spatialpin as sp
from conftest import FAST


def assert_same_json(a, b, path="scene"):
    """Equal structure and text; numbers equal to 1e-12 relative."""
    assert type(a) is type(b), path
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            assert_same_json(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_json(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-12), path
    else:
        assert a == b, path


def test_objects_carry_their_geometry_as_arrays(scene):
    assert len(scene.objects) == 3 and all(o.ok for o in scene.objects)
    for o in scene.objects:
        assert o.center_m.shape == (3,) and o.size_m.shape == (3,) and (o.size_m > 0).all()
        pose = o.world_from_object
        assert pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, 3], o.center_m)
        np.testing.assert_allclose(pose[:3, :3], o.axes)
        np.testing.assert_allclose(o.axes.T @ o.axes, np.eye(3), atol=1e-9)
        assert o.tilt_deg == pytest.approx(np.degrees(o.tilt_rad))
    # A view of the scene's own numbers, not a copy.
    assert not scene.objects[0].center_m.flags.owndata


def test_context_names_every_object(scene):
    text = scene.context()
    for o in scene.objects:
        assert o.name in text


def test_save_and_load_round_trip(scene, tmp_path):
    scene.save(tmp_path / "s")
    assert (tmp_path / "s" / "scene.glb").exists()
    loaded = sp.Scene.load(tmp_path / "s")
    # The folder records where each mesh went; the poses come back to the last bits (a
    # rotation is kept as a quaternion).
    expected = scene.to_json()
    for o in expected["objects"]:
        if o["status"] == "ok":
            o["mesh"]["path"] = f"meshes/obj_{o['id']}.ply"
    assert_same_json(loaded.to_json(), expected)
    loaded.save(tmp_path / "t")
    assert_same_json(sp.Scene.load(tmp_path / "t").to_json(), loaded.to_json())
    # Saving leaves the scene in memory as it was.
    assert all(o["mesh"]["path"] == "" for o in scene.to_json()["objects"])


def test_to_glb_writes_a_gltf_binary(scene, tmp_path):
    scene.to_glb(tmp_path / "scene.glb")
    assert (tmp_path / "scene.glb").read_bytes()[:4] == b"glTF"


def test_scene_from_arrays_equals_the_scene_from_the_folder(frame_dir, tmp_path):
    loaded = sp.Frame.load(frame_dir)
    from_arrays = sp.Frame(loaded.rgb, loaded.depth.copy(), loaded.K, objects=loaded.objects, masks=loaded.masks,
                           meshes=loaded.meshes, amodal_masks=loaded.amodal_masks)
    from_arrays.dir = str(frame_dir)  # what scene.json records as frame_dir
    sp.reconstruct(loaded, **FAST).save(tmp_path / "folder")
    sp.reconstruct(from_arrays, **FAST).save(tmp_path / "arrays")
    assert (tmp_path / "folder" / "scene.json").read_bytes() == (tmp_path / "arrays" / "scene.json").read_bytes()


def test_the_module_and_the_command_build_the_same_scene(frame_dir, tmp_path, cli):
    import subprocess
    subprocess.run([cli, "scene", str(frame_dir), "-o", str(tmp_path / "cli"), "--icosphere-level", "1",
                    "--threads", "2"], check=True, capture_output=True)
    sp.reconstruct(sp.Frame.load(frame_dir), **FAST).save(tmp_path / "py")
    assert (tmp_path / "cli" / "scene.json").read_bytes() == (tmp_path / "py" / "scene.json").read_bytes()


def test_pipeline_reuses_its_backends(frame_dir, scene):
    pipeline = sp.Pipeline(**FAST)
    assert pipeline.reconstruct(sp.Frame.load(frame_dir)).to_json() == scene.to_json()
    assert pipeline.describe()["ablation"] == "none" and "segmenter" in pipeline.describe()


def test_progress_goes_to_logging(frame_dir, caplog):
    with caplog.at_level(logging.INFO, logger="spatialpin"):
        sp.reconstruct(sp.Frame.load(frame_dir), **FAST)
    lines = [r.getMessage() for r in caplog.records if r.name == "spatialpin"]
    assert "perception" in lines
    assert any(line.startswith("object 3/3") for line in lines)


def test_unknown_option_is_a_type_error(frame_dir):
    with pytest.raises(TypeError, match="reconstruct: unknown option 'icosphere'"):
        sp.reconstruct(sp.Frame.load(frame_dir), icosphere=2)


def test_bad_backend_raises_the_commands_message(frame_dir):
    with pytest.raises(sp.Error, match="no-such-backend"):
        sp.reconstruct(sp.Frame.load(frame_dir), segmenter="no-such-backend")
    with pytest.raises(sp.Error, match="shot_angle 'sideways'"):
        sp.reconstruct(sp.Frame.load(frame_dir), shot_angle="sideways")


def test_missing_scene_folder_raises(tmp_path):
    with pytest.raises(sp.Error, match="scene.json"):
        sp.Scene.load(tmp_path)


class InterruptAtFirstObject(logging.Handler):
    """Sends SIGINT (Ctrl-C) when the first object's reconstruction starts."""

    def __init__(self):
        super().__init__()
        self.lines = []

    def emit(self, record):
        self.lines.append(record.getMessage())
        if record.getMessage().startswith("object 1/"):
            signal.raise_signal(signal.SIGINT)


def test_ctrl_c_stops_reconstruct_cleanly(frame_dir, scene):
    logger = logging.getLogger("spatialpin")
    handler = InterruptAtFirstObject()
    logger.addHandler(handler)
    old_level = logger.level
    logger.setLevel(logging.INFO)
    try:
        with pytest.raises(KeyboardInterrupt):
            sp.reconstruct(sp.Frame.load(frame_dir), **FAST)
    finally:
        logger.removeHandler(handler)
        logger.setLevel(old_level)
    # Stopped at the first object: the others never started.
    assert handler.lines[-1].startswith("object 1/3")
    # And nothing is left half-done: the next call runs through.
    assert sp.reconstruct(sp.Frame.load(frame_dir), **FAST).to_json() == scene.to_json()
