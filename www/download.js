// Saves bytes or text as a file through a temporary Blob URL (no server round trip).

/** Offers `data` (a Uint8Array or string) for download as `filename` of MIME `type`. */
export function download(data, filename, type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const link = document.createElement('a');
  link.href = url;
  link.download = filename;
  link.hidden = true;
  document.body.append(link);
  link.click();
  link.remove();
  // After the click has started the download; revoking at once can cancel it in some browsers.
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
