#!/usr/bin/env python3
"""Writes tiny_distance.onnx: a stand-in for an exported LPIPS/DISTS model, used by the tests.

The graph has the interface docs/metrics.md asks of a real export: two float inputs "ref" and
"test" of shape [1, 3, H, W] (H and W dynamic) and one output "distance" holding one value.
It computes mean((conv(ref) - conv(test))^2) with a fixed 4-channel 3x3 convolution, so it is 0
for identical inputs, symmetric and deterministic. Needs Debian's python3-onnx:

    python3 plugins/iqa-dnn/tests/make_tiny_distance_model.py [OUT.onnx]
"""
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def build() -> onnx.ModelProto:
    rng = np.random.default_rng(20240601)
    weights = rng.normal(0.0, 0.5, size=(4, 3, 3, 3)).astype(np.float32)
    bias = rng.normal(0.0, 0.1, size=(4,)).astype(np.float32)
    mean_w = np.full((1, 4, 1, 1), 0.25, dtype=np.float32)
    image = ["N", 3, "H", "W"]
    inputs = [helper.make_tensor_value_info(name, TensorProto.FLOAT, image) for name in ("ref", "test")]
    output = helper.make_tensor_value_info("distance", TensorProto.FLOAT, [1, 1, 1, 1])
    nodes = [
        helper.make_node("Conv", ["ref", "w", "b"], ["f_ref"], kernel_shape=[3, 3], pads=[1, 1, 1, 1]),
        helper.make_node("Conv", ["test", "w", "b"], ["f_test"], kernel_shape=[3, 3], pads=[1, 1, 1, 1]),
        helper.make_node("Sub", ["f_ref", "f_test"], ["diff"]),
        helper.make_node("Mul", ["diff", "diff"], ["square"]),
        # Mean over pixels, then over the 4 channels (a 1x1 convolution with weights 1/4):
        # OpenCV 4.6 mis-evaluates ReduceMean over several axes, these two it runs correctly.
        helper.make_node("GlobalAveragePool", ["square"], ["pooled"]),
        helper.make_node("Conv", ["pooled", "mean_w"], ["distance"], kernel_shape=[1, 1]),
    ]
    graph = helper.make_graph(nodes, "tiny_distance", inputs, [output],
                              initializer=[numpy_helper.from_array(weights, "w"),
                                           numpy_helper.from_array(bias, "b"),
                                           numpy_helper.from_array(mean_w, "mean_w")])
    model = helper.make_model(graph, producer_name="inklearn-tests",
                              opset_imports=[helper.make_opsetid("", 11)])
    model.ir_version = 6
    onnx.checker.check_model(model)
    return model


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "tiny_distance.onnx"
    onnx.save(build(), out)
    print(f"wrote {out}")
