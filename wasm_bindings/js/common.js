// What the JS API's parts share: arguments as JSON for the module, bytes from any buffer.
// Options and other arguments as JSON for the module. NaN and +-Infinity, which JSON cannot carry
// (JSON.stringify would make them null, read as "not given"), travel as their names, so that the
// core's option codec refuses them by the option's name, as the CLI does.
export function encode(value) {
  return JSON.stringify(value ?? {}, (key, v) => (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v));
}

export function toBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new TypeError('expected a Uint8Array or ArrayBuffer');
}

// A handle that owns wasm memory: its methods refuse to run once delete() has freed it.
export class OwnedHandle {
  constructor(handle, what) {
    this._h = handle;
    this._what = what;
  }
  _handle() {
    if (!this._h) throw new Error(`this ${this._what} has been deleted`);
    return this._h;
  }
  delete() {
    if (this._h) {
      this._h.delete();
      this._h = null;
    }
  }
}
