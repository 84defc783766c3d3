#!/usr/bin/python3
"""Writes the tiny ONNX models the models_test suite runs (src/spatialpin/models/testdata).

Run with Debian's interpreter, which has python3-onnx:  /usr/bin/python3 scripts/make_test_models.py
Each graph computes a known function of its input so the C++ tests can check
pre- and post-processing against values computed by hand.
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src", "spatialpin", "models", "testdata")
H, W = 12, 16  # model input size (the model cards say the same)


def conv_model(name, weights, bias, out_name, pool=False):
    """out = Conv1x1(x) with fixed weights, optionally after GlobalAveragePool."""
    x = helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, H, W])
    out_ch = weights.shape[0]
    out_shape = [1, out_ch, 1, 1] if pool else [1, out_ch, H, W]
    y = helper.make_tensor_value_info(out_name, TensorProto.FLOAT, out_shape)
    inits = [numpy_helper.from_array(weights.astype(np.float32), "w"),
             numpy_helper.from_array(bias.astype(np.float32), "b")]
    nodes = []
    conv_in = "image"
    if pool:
        nodes.append(helper.make_node("GlobalAveragePool", ["image"], ["pooled"]))
        conv_in = "pooled"
    nodes.append(helper.make_node("Conv", [conv_in, "w", "b"], [out_name], kernel_shape=[1, 1]))
    graph = helper.make_graph(nodes, name, [x], [y], inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)], producer_name="spatialpin")
    model.ir_version = 6
    onnx.checker.check_model(model)
    onnx.save(model, os.path.join(OUT, name + ".onnx"))


def main():
    os.makedirs(OUT, exist_ok=True)
    # depth = 0.2 r + 0.3 g + 0.5 b + 1.0 on the normalised input (channel order per card).
    conv_model("affine_depth", np.array([0.2, 0.3, 0.5]).reshape(1, 3, 1, 1), np.array([1.0]), "depth")
    # Two output channels: a card expecting one depth map must reject it.
    conv_model("two_channel_depth", np.ones((2, 3, 1, 1)), np.zeros(2), "depth")
    # fov_v_deg = 40 + 20 * mean(channel 0).
    conv_model("affine_fov", np.array([20.0, 0.0, 0.0]).reshape(1, 3, 1, 1), np.array([40.0]), "fov", pool=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
