import numpy as np
import pytest

import spatialpin as sp


def arrays(frame):
    return dict(rgb=frame.rgb, depth=frame.depth.copy(), K=frame.K, objects=frame.objects, masks=frame.masks,
                meshes=frame.meshes)


def test_load_reads_the_frame_folder(frame_dir):
    frame = sp.Frame.load(frame_dir)
    h, w = frame.rgb.shape[:2]
    assert (h, w) == (240, 320) and frame.rgb.dtype == np.uint8
    assert frame.depth.shape == (h, w) and frame.depth.dtype == np.float32 and frame.depth.max() > 0
    assert frame.K.shape == (3, 3)
    assert [o["id"] for o in frame.objects] == sorted(frame.masks)
    assert all(m.dtype == bool and m.shape == (h, w) and m.any() for m in frame.masks.values())
    assert frame.dir == str(frame_dir)


def test_float_depth_is_shared_not_copied(frame_dir):
    a = arrays(sp.Frame.load(frame_dir))
    frame = sp.Frame(**a)
    assert np.shares_memory(frame.depth, a["depth"])
    np.testing.assert_array_equal(frame.rgb, a["rgb"])
    assert frame.objects == a["objects"]


def test_uint16_depth_takes_its_scale(frame_dir):
    a = arrays(sp.Frame.load(frame_dir))
    mm = np.round(a["depth"] * 1000).astype(np.uint16)
    frame = sp.Frame(a["rgb"], mm, a["K"], depth_scale_m=0.001)
    np.testing.assert_allclose(frame.depth, mm * 0.001, atol=1e-6)


def test_invalid_depth_pixels_become_zero_without_touching_the_input(frame_dir):
    a = arrays(sp.Frame.load(frame_dir))
    depth = a["depth"]
    depth[0, 0], depth[0, 1] = np.nan, -1
    frame = sp.Frame(a["rgb"], depth, a["K"])
    assert frame.depth[0, 0] == 0 and frame.depth[0, 1] == 0
    assert np.isnan(depth[0, 0])


def test_masks_alone_name_their_objects(frame_dir):
    a = arrays(sp.Frame.load(frame_dir))
    frame = sp.Frame(a["rgb"], a["depth"], a["K"], masks=a["masks"])
    assert [(o["id"], o["name"]) for o in frame.objects] == [(i, f"object {i}") for i in sorted(a["masks"])]


@pytest.mark.parametrize("change, message", [
    (lambda a: a.update(rgb=a["rgb"][..., 0]), "rgb: expected an H x W x 3 uint8"),
    (lambda a: a.update(depth=a["depth"][:-1]), "depth: is 320x239 but the rgb image is 320x240"),
    (lambda a: a.update(depth=np.zeros_like(a["depth"])), "depth: has no valid depth"),
    (lambda a: a.update(objects=[{"name": "mug"}]), "objects[0]: id: missing"),
    (lambda a: a.update(objects=[{"id": 1}, {"id": 1}]), "objects[1]: id 1 is repeated"),
    (lambda a: a.update(masks={0: np.zeros((3, 3), bool)}), "masks[0]: is 3x3 but the rgb image is 320x240"),
])
def test_bad_arrays_raise_naming_the_part(frame_dir, change, message):
    a = arrays(sp.Frame.load(frame_dir))
    change(a)
    with pytest.raises(sp.Error, match=None) as e:
        sp.Frame(**a)
    assert message in str(e.value)


def test_missing_folder_raises_the_loaders_message(tmp_path):
    with pytest.raises(sp.Error) as e:
        sp.Frame.load(tmp_path / "nope")
    assert str(e.value) == f"{tmp_path / 'nope'}: frame folder does not exist"
