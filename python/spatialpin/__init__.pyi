from os import PathLike
from typing import Any, Callable, Literal, Mapping, Sequence

import numpy as np
import numpy.typing as npt

__version__: str
_Path = str | PathLike[str]

class Error(RuntimeError): ...
class NoPathError(Error): ...

class Frame:
    """One image and what came with it (a frame folder in memory)."""
    def __init__(
        self,
        rgb: npt.NDArray[np.uint8],
        depth: npt.NDArray[np.float32] | npt.NDArray[np.uint16] | None = None,
        K: npt.ArrayLike | None = None,
        depth_scale_m: float | None = None,
        objects: Sequence[Mapping[str, Any]] | None = None,
        masks: Mapping[int, npt.NDArray[np.bool_]] | None = None,
        meshes: Mapping[int, _Path] | None = None,
        amodal_masks: Mapping[int, npt.NDArray[np.bool_]] | None = None,
    ) -> None: ...
    @staticmethod
    def load(path: _Path) -> Frame: ...
    dir: str
    @property
    def rgb(self) -> npt.NDArray[np.uint8]: ...
    @property
    def depth(self) -> npt.NDArray[np.float32] | None: ...
    @property
    def K(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def objects(self) -> list[dict[str, Any]]: ...
    @property
    def masks(self) -> dict[int, npt.NDArray[np.bool_]]: ...
    @property
    def amodal_masks(self) -> dict[int, npt.NDArray[np.bool_]]: ...
    @property
    def meshes(self) -> dict[int, str]: ...

class SceneObject:
    id: int
    name: str
    description: str
    ok: bool
    failure_reason: str
    mesh_source: str
    tilt_rad: float
    @property
    def center_m(self) -> npt.NDArray[np.float64]: ...
    @property
    def world_from_object(self) -> npt.NDArray[np.float64]: ...
    @property
    def axes(self) -> npt.NDArray[np.float64]: ...
    @property
    def size_m(self) -> npt.NDArray[np.float64]: ...
    @property
    def tilt_deg(self) -> float: ...

class Scene:
    @property
    def objects(self) -> list[SceneObject]: ...
    def object(self, id: int) -> SceneObject: ...
    @property
    def frame_dir(self) -> str: ...
    @property
    def frame_source(self) -> str: ...
    @property
    def K(self) -> npt.NDArray[np.float64]: ...
    @property
    def world_from_camera(self) -> npt.NDArray[np.float64]: ...
    @property
    def size_m(self) -> npt.NDArray[np.float64]: ...
    def context(self) -> str: ...
    def to_json(self) -> dict[str, Any]: ...
    def save(self, path: _Path) -> None: ...
    @staticmethod
    def load(path: _Path) -> Scene: ...
    def to_glb(self, path: _Path) -> None: ...

class Pipeline:
    def __init__(self, **options: Any) -> None: ...
    def reconstruct(self, frame: Frame) -> Scene: ...
    def describe(self) -> dict[str, Any]: ...

class Answer:
    text: str
    value_si: float | None
    unit_si: str
    yes: bool | None
    object_ids: list[int]
    axis: str
    template: str
    evidence: str
    @property
    def type(self) -> str: ...
    def to_dict(self, question: str = "") -> dict[str, Any]: ...

class Trajectory:
    t_s: npt.NDArray[np.float64]
    positions: npt.NDArray[np.float64]
    quaternions_wxyz: npt.NDArray[np.float64]
    poses: npt.NDArray[np.float64]
    @property
    def object(self) -> int: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def planning_ms(self) -> float: ...
    @property
    def sample_rate_hz(self) -> float: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __len__(self) -> int: ...

def reconstruct(
    frame: Frame,
    *,
    shot_angle: Literal["horizontal", "top-down", "bottom-up"] | None = ...,
    depth_lift: bool = ...,
    icosphere_level: int = ...,
    template_alpha: float = ...,
    template_beta: float = ...,
    template_gamma: float = ...,
    threads: int = ...,
    seed: int = ...,
    config: _Path | None = ...,
    depth: str | None = ...,
    intrinsics: str | None = ...,
    model_card: _Path | None = ...,
    segmenter: str | None = ...,
    detector: str | None = ...,
    inpainter: str | None = ...,
    reconstructor: str | None = ...,
    one_step: bool = ...,
    ablation: Literal["none", "no-2d", "no-coarse", "no-fine", "no-3d"] = ...,
    vlm: bool | Mapping[str, Any] = ...,
) -> Scene: ...
def ask(scene: Scene, question: str, answerer: Literal["geometric", "vlm"] = "geometric") -> Answer: ...
def compare(scene_a: Scene, scene_b: Scene, questions: Sequence[str] = ..., color: bool = True) -> dict[str, Any]: ...
def plan(scene: Scene, plan: str | Mapping[str, Any], object_id: int = -1, seed: int = 1) -> Trajectory: ...
def stack(
    scene: Scene,
    pick: int,
    onto: int,
    policy: Literal["direct", "vlm"] = "direct",
    drop_height_cm: float | None = None,
    grasp_fraction: float | None = None,
    seed: int = 1,
) -> Trajectory: ...
def synth(
    out_dir: _Path,
    scenes: int,
    seed: int,
    min_objects: int = 1,
    max_objects: int = 7,
    width: int = 640,
    height: int = 480,
    force: bool = False,
) -> dict[str, Any]: ...
def eval_vqa(
    bench: _Path,
    answerer: Literal["geometric", "vlm", "vlm-only"] | Callable[[dict[str, Any], list[Scene]], str] = "geometric",
    out: _Path | None = None,
    jobs: int = 1,
    **options: Any,
) -> dict[str, Any]: ...
