//! GPU failures become errors, not aborts: wgpu's default for an error no call returns is to
//! panic; the device the renderer opens keeps it and returns it from the next wait.

use gonio_render::{Error, Shading};

use crate::common::{bake, downlight, floor, frame, out, renderer, scene, top_camera};

#[test]
fn a_gpu_validation_error_is_returned_not_a_panic() {
    let r = renderer();
    let gpu = r.gpu();
    // MAP_READ and MAP_WRITE together are invalid: wgpu reports it through the device's
    // error callback, not as a result of the call.
    let _bad = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid on purpose"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: false,
    });
    let e = gpu.wait_idle().unwrap_err();
    assert!(matches!(e, Error::Gpu { .. }), "{e:?}");
    assert!(
        !e.is_bad_input(),
        "a GPU failure is the machine's, exit code 1"
    );
    assert!(
        std::error::Error::source(&e).is_some(),
        "wgpu's error is kept"
    );
    // Taken once: the next wait is clean again.
    gpu.wait_idle().unwrap();
}

#[test]
fn a_lost_device_fails_the_render_with_an_error() {
    let r = renderer();
    let camera = top_camera(3.0, 60.0);
    let ones = bake(16, 1.0, |_, _| 1.0);
    let s = scene(
        floor(),
        vec![ones],
        vec![downlight("a", [0.0, 2.0, 0.0], 100.0)],
        camera,
        32,
    );
    let gpu_scene = r.upload(&s, 16).unwrap();
    // It renders before the loss…
    r.render_image(&gpu_scene, &frame(&s, Shading::Physical), &out(32))
        .unwrap();
    r.gpu().device.destroy();
    // …and after it, the render is an error naming the loss or what failed with it.
    let e = r
        .render_image(&gpu_scene, &frame(&s, Shading::Physical), &out(32))
        .unwrap_err();
    assert!(
        matches!(e, Error::DeviceLost { .. } | Error::Gpu { .. }),
        "{e:?}"
    );
    assert!(!e.is_bad_input());
}
