// Page side of the worker protocol: request ids, promises, a progress indicator for calls that
// run longer than 200 ms, and cancellation by restarting the worker.
export class WorkerClient {
  constructor(url, { onBusy, onIdle, onProgress } = {}) {
    this.url = url;
    this.onBusy = onBusy || (() => {});
    this.onIdle = onIdle || (() => {});
    this.onProgress = onProgress || (() => {});
    this.nextId = 1;
    this.pending = new Map(); // id -> {resolve, reject, timer, stage}
    this._start();
  }

  _start() {
    this.worker = new Worker(this.url, { type: 'module' });
    this.worker.onmessage = (e) => this._receive(e.data);
    this.worker.onerror = (e) => {
      const message = e.message || 'the worker failed to start';
      for (const p of this.pending.values()) p.reject(new Error(message));
      this._clear();
    };
  }

  _receive({ id, type, value, stage, message }) {
    const p = this.pending.get(id);
    if (!p) return;
    if (type === 'progress') {
      p.stage = stage;
      this.onProgress(stage, value);
      return;
    }
    clearTimeout(p.timer);
    this.pending.delete(id);
    if (this.pending.size === 0) this.onIdle();
    if (type === 'result') p.resolve(value);
    else p.reject(new Error(message));
  }

  _clear() {
    for (const p of this.pending.values()) clearTimeout(p.timer);
    this.pending.clear();
    this.onIdle();
  }

  /** Sends {op, args}; resolves with the result value, rejects with an Error. */
  call(op, args = {}, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      const entry = { resolve, reject, stage: op };
      entry.timer = setTimeout(() => {
        this.onBusy(entry.stage);
        this.onProgress(entry.stage);
      }, 200);
      this.pending.set(id, entry);
      this.worker.postMessage({ id, op, args }, transfer);
    });
  }

  /** Stops whatever the worker is doing: pending calls reject with {cancelled: true}. */
  restart() {
    this.worker.terminate();
    for (const p of this.pending.values()) {
      const err = new Error('cancelled');
      err.cancelled = true;
      p.reject(err);
    }
    this._clear();
    this._start();
  }
}
