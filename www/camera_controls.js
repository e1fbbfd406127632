// Wheel zoom (about the pointer), drag pan and double-click reset of the race view; keys + and
// - zoom about the centre and 0 resets (not while typing). The hover tooltip keeps working: a
// drag only starts once the pointer moves with the button held.

/** Zoom per wheel "line" (deltaY of about 100 px per notch gives ×1.16). */
const ZOOM_PER_PX = 0.0015;
/** Zoom per key press. */
const KEY_ZOOM = 1.25;

/** Wires the camera gestures on `canvas` to `sandbox`; `render()` redraws. */
export function setupCameraControls(sandbox, canvas, render) {
  canvas.addEventListener(
    'wheel',
    (event) => {
      event.preventDefault();
      const lines = event.deltaMode === 1 ? 33 : event.deltaMode === 2 ? 400 : 1;
      sandbox.zoomAt(event.offsetX, event.offsetY, Math.exp(-event.deltaY * lines * ZOOM_PER_PX));
      render();
    },
    { passive: false },
  );
  let drag = null;
  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0) return;
    drag = { x: event.clientX, y: event.clientY, id: event.pointerId };
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!drag || event.pointerId !== drag.id || (event.buttons & 1) === 0) return;
    if (!canvas.hasPointerCapture(drag.id)) canvas.setPointerCapture(drag.id);
    sandbox.panBy(event.clientX - drag.x, event.clientY - drag.y);
    drag.x = event.clientX;
    drag.y = event.clientY;
    canvas.classList.add('panning');
    render();
  });
  const end = () => {
    drag = null;
    canvas.classList.remove('panning');
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('dblclick', () => {
    sandbox.resetCamera();
    render();
  });
  window.addEventListener('keydown', (event) => {
    if (event.target.closest?.('input, textarea, select') || event.ctrlKey || event.metaKey || event.altKey) return;
    const centre = [canvas.clientWidth / 2, canvas.clientHeight / 2];
    if (event.key === '+' || event.key === '=') sandbox.zoomAt(...centre, KEY_ZOOM);
    else if (event.key === '-') sandbox.zoomAt(...centre, 1 / KEY_ZOOM);
    else if (event.key === '0') sandbox.resetCamera();
    else return;
    render();
  });
}
