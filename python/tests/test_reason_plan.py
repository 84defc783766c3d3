import numpy as np
import pytest

import spatialpin as sp

PLAN_TEXT = """Task name: lift object 0 over object 1
Manipulating obj idx: 0
Interacting obj idx: 1
1. translate_tar_obj: Move Obj [0] to [0, 0, 20] cm relative to Obj [1]
"""


def test_ask_answers_a_number_in_si(scene):
    answer = sp.ask(scene, "How tall is object 0?")
    assert answer.type == "number" and answer.unit_si == "m"
    assert 0 < answer.value_si < 1
    assert "cm" in answer.text and answer.evidence
    assert answer.to_dict("How tall is object 0?")["value_si"] == answer.value_si


def test_ask_yes_no_and_outside_the_templates(scene):
    a = sp.ask(scene, "Is object 0 left of object 1?")
    assert a.type == "yes_no" and a.yes == (scene.object(0).center_m[0] < scene.object(1).center_m[0])
    assert sp.ask(scene, "What colour is the sky?").type == "not_template"


def test_ask_errors(scene):
    with pytest.raises(sp.Error, match="object 9 is not in the scene"):
        sp.ask(scene, "How tall is object 9?")
    with pytest.raises(sp.Error, match="built without a VLM"):
        sp.ask(scene, "How tall is object 0?", answerer="vlm")


def test_compare_a_scene_with_itself_sees_no_change(scene):
    change = sp.compare(scene, scene, ["Did the camera move?"])
    assert change["schema"] == "spatialpin-change/1"
    assert not any(o["moved"] for o in change["objects"])
    assert change["answers"][0]["question"] == "Did the camera move?"


def test_plan_text_gives_a_timed_trajectory(scene):
    t = sp.plan(scene, PLAN_TEXT, 0)
    n = len(t)
    assert n > 2 and t.t_s.shape == (n,) and t.positions.shape == (n, 3)
    assert t.quaternions_wxyz.shape == (n, 4) and t.poses.shape == (n, 4, 4)
    assert (np.diff(t.t_s) > 0).all() and t.t_s[-1] == pytest.approx(t.duration_s)
    np.testing.assert_allclose(t.positions[0], scene.object(0).center_m, atol=1e-9)
    np.testing.assert_allclose(t.poses[:, :3, 3], t.positions)
    assert np.linalg.norm(t.positions[-1] - t.positions[0]) > 0.05
    assert t.to_dict()["trajectory"]["schema"] == "spatialpin-trajectory/1"


def test_plan_dict_equals_the_text(scene):
    as_dict = sp.plan(scene, PLAN_TEXT, 0).to_dict()["plan"]
    np.testing.assert_array_equal(sp.plan(scene, as_dict).positions, sp.plan(scene, PLAN_TEXT, 0).positions)


def test_plan_errors(scene):
    with pytest.raises(sp.Error, match="plan line 4"):
        sp.plan(scene, PLAN_TEXT.replace("Obj [1]", "Obj [7]"), 0)
    with pytest.raises(TypeError):
        sp.plan(scene, 42, 0)


def test_stack_puts_one_object_on_another(scene):
    t = sp.stack(scene, 0, 1)
    doc = t.to_dict()["stack"]
    assert doc["pick"] == 0 and doc["onto"] == 1 and "success" in str(doc)
    assert t.object == 0 and len(t) > 2
    with pytest.raises(sp.Error):
        sp.stack(scene, 0, 0)


def test_synth_and_eval_vqa(synth_dir, tmp_path):
    index = sp.synth(tmp_path / "d", 1, 3, min_objects=2, max_objects=2, width=320, height=240)
    assert index["schema"] == "spatialpin-synth-index/1" and len(index["scenes"]) == 1
    metrics = sp.eval_vqa(tmp_path / "d", icosphere_level=1, threads=2)
    assert metrics["all"]["questions"] > 0
    seen = []

    def answerer(question, scenes):
        seen.append(question["id"])
        assert isinstance(scenes[0], sp.Scene)
        return sp.ask(scenes[0], question["question"]).text

    mine = sp.eval_vqa(tmp_path / "d", answerer=answerer, icosphere_level=1, threads=2)
    assert len(seen) == mine["all"]["questions"]
    with pytest.raises(sp.Error, match="answerer 'oracle'"):
        sp.eval_vqa(tmp_path / "d", answerer="oracle")


def test_synth_refuses_a_folder_with_user_files(tmp_path):
    (tmp_path / "mine.txt").write_text("keep")
    with pytest.raises(sp.Error):
        sp.synth(tmp_path, 1, 1)
    assert (tmp_path / "mine.txt").read_text() == "keep"
