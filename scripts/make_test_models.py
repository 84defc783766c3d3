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


def save(graph):
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)], producer_name="spatialpin")
    model.ir_version = 6
    onnx.checker.check_model(model)
    onnx.save(model, os.path.join(OUT, graph.name + ".onnx"))


def box_mask_model():
    """A box-prompted segmenter whose mask is its box: logits = 40 * min(u - x0, x1 - u, v - y0, y1 - v)
    at each pixel centre (u, v) in normalised input coordinates, for box = [x0, y0, x1, y1] normalised.
    The image passes a zero-weight convolution so the graph has the segmenter's two inputs."""
    u = (np.arange(W) + 0.5) / W
    v = (np.arange(H) + 0.5) / H
    uu, vv = np.meshgrid(u, v)
    grid = np.stack([uu, -uu, vv, -vv])[None]  # 1x4xHxW
    signs = np.diag([-1.0, -1.0, 1.0, 1.0])[[0, 2, 1, 3]].reshape(4, 4, 1, 1)  # [-x0, x1, -y0, y1]
    inits = [numpy_helper.from_array(np.array([1, 4, 1, 1], dtype=np.int64), "box_shape"),
             numpy_helper.from_array(signs.astype(np.float32), "signs"),
             numpy_helper.from_array(np.zeros(0, dtype=np.float32), "roi"),
             numpy_helper.from_array(np.array([1, 1, H, W], dtype=np.float32), "scales"),
             numpy_helper.from_array(grid.astype(np.float32), "grid"),
             numpy_helper.from_array(np.array([40.0], dtype=np.float32), "gain"),
             numpy_helper.from_array(np.zeros((1, 3, 1, 1), dtype=np.float32), "zero_w")]
    nodes = [helper.make_node("Reshape", ["box", "box_shape"], ["box4"]),
             helper.make_node("Conv", ["box4", "signs"], ["signed"], kernel_shape=[1, 1]),
             helper.make_node("Resize", ["signed", "roi", "scales"], ["spread"], mode="nearest"),
             helper.make_node("Add", ["spread", "grid"], ["dist"]),
             helper.make_node("Split", ["dist"], ["d0", "d1", "d2", "d3"], axis=1),
             helper.make_node("Min", ["d0", "d1"], ["m01"]),
             helper.make_node("Min", ["d2", "d3"], ["m23"]),
             helper.make_node("Min", ["m01", "m23"], ["m"]),
             helper.make_node("Mul", ["m", "gain"], ["scaled"]),
             helper.make_node("Conv", ["image", "zero_w"], ["image_term"], kernel_shape=[1, 1]),
             helper.make_node("Add", ["scaled", "image_term"], ["mask"])]
    save(helper.make_graph(nodes, "box_mask", [
        helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, H, W]),
        helper.make_tensor_value_info("box", TensorProto.FLOAT, [1, 4])],
        [helper.make_tensor_value_info("mask", TensorProto.FLOAT, [1, 1, H, W])], inits))


def fill_inpaint_model():
    """A LaMa-style inpainter that paints the hole one colour: out = image * (1 - mask) + mask * FILL,
    FILL = (0.2, 0.4, 0.6) in the fed channel order; mask is 1 in the hole."""
    inits = [numpy_helper.from_array(-np.ones((3, 1, 1, 1), dtype=np.float32), "neg"),
             numpy_helper.from_array(np.ones(3, dtype=np.float32), "one"),
             numpy_helper.from_array(np.array([0.2, 0.4, 0.6], dtype=np.float32).reshape(3, 1, 1, 1), "fill")]
    nodes = [helper.make_node("Conv", ["mask", "neg", "one"], ["keep"], kernel_shape=[1, 1]),
             helper.make_node("Conv", ["mask", "fill"], ["painted"], kernel_shape=[1, 1]),
             helper.make_node("Mul", ["image", "keep"], ["kept"]),
             helper.make_node("Add", ["kept", "painted"], ["inpainted"])]
    save(helper.make_graph(nodes, "fill_inpaint", [
        helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, H, W]),
        helper.make_tensor_value_info("mask", TensorProto.FLOAT, [1, 1, H, W])],
        [helper.make_tensor_value_info("inpainted", TensorProto.FLOAT, [1, 3, H, W])], inits))


def attention_scale_model():
    """SAM's attention logits: out = (X @ X^T) / 4 for X = image reshaped to 3x(H*W), as 1x1x3x3.
    OpenCV 4.6's layer fusion silently drops the Div after a MatMul of two variable inputs."""
    inits = [numpy_helper.from_array(np.array([3, H * W], dtype=np.int64), "rows"),
             numpy_helper.from_array(np.array([4.0], dtype=np.float32), "four"),
             numpy_helper.from_array(np.array([1, 1, 3, 3], dtype=np.int64), "out_shape")]
    nodes = [helper.make_node("Reshape", ["image", "rows"], ["x"]),
             helper.make_node("Transpose", ["x"], ["xt"], perm=[1, 0]),
             helper.make_node("MatMul", ["x", "xt"], ["gram"]),
             helper.make_node("Div", ["gram", "four"], ["scaled"]),
             helper.make_node("Reshape", ["scaled", "out_shape"], ["depth"])]
    save(helper.make_graph(nodes, "attention_scale", [
        helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, H, W])],
        [helper.make_tensor_value_info("depth", TensorProto.FLOAT, [1, 1, 3, 3])], inits))


def unsupported_op_model():
    """A graph with an op OpenCV 4.6 cannot load (Trilu, used by attention masks)."""
    nodes = [helper.make_node("Trilu", ["image"], ["depth"], name="causal_mask", upper=1)]
    graph = helper.make_graph(nodes, "unsupported_op", [
        helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, H, W])],
        [helper.make_tensor_value_info("depth", TensorProto.FLOAT, [1, 3, H, W])])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 14)], producer_name="spatialpin")
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, os.path.join(OUT, "unsupported_op.onnx"))


def main():
    os.makedirs(OUT, exist_ok=True)
    # depth = 0.2 r + 0.3 g + 0.5 b + 1.0 on the normalised input (channel order per card).
    conv_model("affine_depth", np.array([0.2, 0.3, 0.5]).reshape(1, 3, 1, 1), np.array([1.0]), "depth")
    # Two output channels: a card expecting one depth map must reject it.
    conv_model("two_channel_depth", np.ones((2, 3, 1, 1)), np.zeros(2), "depth")
    # fov_v_deg = 40 + 20 * mean(channel 0).
    conv_model("affine_fov", np.array([20.0, 0.0, 0.0]).reshape(1, 3, 1, 1), np.array([40.0]), "fov", pool=True)
    box_mask_model()
    fill_inpaint_model()
    attention_scale_model()
    unsupported_op_model()
    return 0


if __name__ == "__main__":
    sys.exit(main())
