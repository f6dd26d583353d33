"""The harness itself: what a handler raises reaches the test's error watch,
though Blender prints it from C."""

import bpy


def test_a_raising_depsgraph_handler_is_caught(empty_scene, no_errors_printed):
    def broken(scene, depsgraph):
        raise ValueError("handler broke")

    assert no_errors_printed.found() == []
    bpy.app.handlers.depsgraph_update_post.append(broken)
    try:
        bpy.context.scene.frame_current += 1
        bpy.context.view_layer.update()
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(broken)
    assert no_errors_printed.found() == ["Traceback (most recent call last)",
                                         "Error in bpy.app.handlers"]
    assert "handler broke" in no_errors_printed.text
    no_errors_printed.forget()  # printed on purpose: the test passes
