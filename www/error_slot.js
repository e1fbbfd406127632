// A panel's error line: shows a message (as text) or hides itself.

/** `{show(message), clear()}` for the element `el`. */
export function errorSlot(el) {
  return {
    show: (message) => {
      el.textContent = message;
      el.hidden = false;
    },
    clear: () => {
      el.textContent = '';
      el.hidden = true;
    },
  };
}
