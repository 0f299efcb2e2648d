"""Offscreen video of a run: tracking camera, 30 fps, H.264 through imageio-ffmpeg, with a
caption band (step, (e, s, p), monitor status) drawn on each frame.

The video is encoded to a temporary file beside the target and renamed when it is closed (on
errors and Ctrl-C too), so the target is either absent or a complete, playable file.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from types import TracebackType

import mujoco
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from wbl_mujoco.exceptions import OutputError
from wbl_mujoco.record.atomic import umask


def tracking_camera(body_id: int, distance: float = 3.6, azimuth: float = 90.0,
                    elevation: float = -12.0) -> mujoco.MjvCamera:
    """A camera following ``body_id`` from the robot's left side (azimuth 90 deg looks +y)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = body_id
    cam.distance = distance
    cam.azimuth = azimuth
    cam.elevation = elevation
    return cam


class VideoRecorder:
    """Captures frames at ``fps`` of simulation time.

    Args:
        path: the .mp4 to write.
        model: the compiled scene.
        camera: the camera to render from (e.g. :func:`tracking_camera`).
        fps: frames per simulated second.
        width, height: frame size [px] (even numbers, as H.264 wants).
    """

    def __init__(self, path: str | Path, model: mujoco.MjModel, camera: mujoco.MjvCamera,
                 fps: int = 30, width: int = 960, height: int = 540) -> None:
        import imageio.v2 as imageio

        self.path = Path(path)
        if not self.path.parent.is_dir():
            raise OutputError(f"cannot write {self.path}: folder {self.path.parent} does not "
                              "exist")
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{self.path.stem}.", suffix=".mp4",
                                       dir=self.path.parent)
            os.close(fd)
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror}") from None
        self._tmp = Path(tmp)
        self.fps = fps
        self.camera = camera
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._renderer = mujoco.Renderer(model, height=height, width=width)
        self._writer = imageio.get_writer(str(self._tmp), fps=fps, codec="libx264",
                                          quality=7, macro_block_size=1, format="FFMPEG")
        self._next_t = 0.0
        self.frames = 0
        self._font = ImageFont.load_default()
        self.closed = False

    def due(self, t: float) -> bool:
        """True when simulation time ``t`` [s] has reached the next frame."""
        return t + 1e-9 >= self._next_t

    def capture(self, data: mujoco.MjData, caption: str = "") -> None:
        """Render the current state with ``caption`` and append the frame."""
        self._renderer.update_scene(data, camera=self.camera)
        frame = self._renderer.render()
        if caption:
            img = Image.fromarray(frame)
            draw = ImageDraw.Draw(img)
            h = img.height
            draw.rectangle([0, h - 26, img.width, h], fill=(0, 0, 0))
            draw.text((8, h - 21), caption, fill=(255, 255, 255), font=self._font)
            frame = np.asarray(img)
        self._writer.append_data(frame)
        self.frames += 1
        self._next_t += 1.0 / self.fps

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.close()
            self._renderer.close()
            if self.frames:
                os.chmod(self._tmp, 0o666 & ~umask())  # mkstemp makes 0600
                os.replace(self._tmp, self.path)
        finally:
            self._tmp.unlink(missing_ok=True)

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
