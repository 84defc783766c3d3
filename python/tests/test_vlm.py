"""The VLM answerer through the module: a real OpenAI-compatible HTTP server on loopback, scripted by stage."""

import http.server
import json
import threading

import pytest

import spatialpin as sp


class ScriptedVlm(http.server.ThreadingHTTPServer):
    """Answers /v1/chat/completions by the stage its prompt asks for; records each prompt."""

    def __init__(self):
        super().__init__(("127.0.0.1", 0), ScriptedVlmHandler)
        self.prompts = []
        self.thread = threading.Thread(target=self.serve_forever, daemon=True)
        self.thread.start()

    @property
    def base_url(self):
        return f"http://127.0.0.1:{self.server_address[1]}/v1"

    def reply(self, prompt):
        if "Find every distinct object" in prompt:
            return "\n".join(f"Object {i}: name=thing {i}; color=red; texture=matte; location=centre" for i in range(2))
        if "Conclusion:" in prompt:
            return "Visual cues: a table from the side.\nSpatial data: wide and shallow.\nConclusion: horizontal"
        if "Question about this scene:" in prompt:
            return "Reasoning: from the numbers.\nAnswer: 12 cm"
        if "in the image alone" in prompt:
            return "Reasoning: it looks that way.\nAnswer: 9 cm"
        return "Two things stand on a table."


class ScriptedVlmHandler(http.server.BaseHTTPRequestHandler):
    def do_POST(self):
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        content = body["messages"][-1]["content"]
        prompt = content if isinstance(content, str) else " ".join(p.get("text", "") for p in content)
        self.server.prompts.append(prompt)
        text = self.server.reply(prompt)
        out = json.dumps({"id": "x", "object": "chat.completion", "model": body.get("model", ""),
                          "choices": [{"index": 0, "message": {"role": "assistant", "content": text},
                                       "finish_reason": "stop"}],
                          "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(out)))
        self.end_headers()
        self.wfile.write(out)

    def log_message(self, *args):
        pass


@pytest.fixture
def vlm():
    server = ScriptedVlm()
    yield server
    server.shutdown()
    server.server_close()


def test_eval_vqa_with_the_vlm_answerer(vlm, tmp_path):
    sp.synth(tmp_path / "d", 1, 3, min_objects=2, max_objects=2, width=320, height=240)
    metrics = sp.eval_vqa(tmp_path / "d", answerer="vlm", out=tmp_path / "out", icosphere_level=1, threads=2,
                          vlm={"base_url": vlm.base_url, "model": "test-model"})
    results = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert metrics["all"]["questions"] == len(results) > 0
    one_image = [r for r in results if len(r["frames"]) == 1]
    assert one_image and all(r["reply"] == "12 cm" for r in one_image)
    asked = [p for p in vlm.prompts if "Question about this scene:" in p]
    assert len(asked) == len(one_image)
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["config"]["answerer"] == "vlm"


def test_eval_vqa_with_the_vlm_alone(vlm, tmp_path):
    sp.synth(tmp_path / "d", 1, 3, min_objects=2, max_objects=2, width=320, height=240)
    sp.eval_vqa(tmp_path / "d", answerer="vlm-only", out=tmp_path / "out", icosphere_level=1, threads=2,
                vlm={"base_url": vlm.base_url, "model": "test-model"})
    results = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert results and all(r["reply"] == "9 cm" for r in results)
    # The baseline sees no progressive prompting and no 3D context.
    assert len(vlm.prompts) == len(results)
    assert not any("spatial context" in p for p in vlm.prompts)


def test_the_vlm_answerer_needs_a_vlm(tmp_path):
    sp.synth(tmp_path / "d", 1, 3, min_objects=2, max_objects=2, width=320, height=240)
    with pytest.raises(sp.Error, match="answerer 'vlm': the pipeline has no VLM"):
        sp.eval_vqa(tmp_path / "d", answerer="vlm")


def test_ask_a_vlm_scene(vlm, frame_dir):
    scene = sp.reconstruct(sp.Frame.load(frame_dir), icosphere_level=1, threads=2,
                           vlm={"base_url": vlm.base_url, "model": "test-model"})
    answer = sp.ask(scene, "How tall is thing 0?", answerer="vlm")
    assert answer.text == "12 cm"
