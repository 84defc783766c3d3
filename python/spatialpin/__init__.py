"""spatialpin: one image to a metric 3D scene, spatial questions, motion plans.

    import spatialpin as sp
    frame = sp.Frame(rgb, depth, K, objects=[{"id": 0, "name": "mug"}], masks={0: mask})
    scene = sp.reconstruct(frame)
    print(sp.ask(scene, "How tall is object 0?").value_si)
    traj = sp.plan(scene, "rotate_self: Rotate Obj [0] around its local [z] axis by [90] degrees", 0)

Progress goes to logging.getLogger("spatialpin") (INFO); errors raise spatialpin.Error.
"""

import logging

from ._native import (  # noqa: F401  (the public API)
    Answer,
    Error,
    Frame,
    NoPathError,
    Pipeline,
    Scene,
    SceneObject,
    Trajectory,
    __version__,
    ask,
    compare,
    eval_vqa,
    plan,
    reconstruct,
    stack,
    synth,
)

# A library leaves handlers to the application.
logging.getLogger("spatialpin").addHandler(logging.NullHandler())

__all__ = [
    "Answer", "Error", "Frame", "NoPathError", "Pipeline", "Scene", "SceneObject", "Trajectory",
    "ask", "compare", "eval_vqa", "plan", "reconstruct", "stack", "synth",
]
