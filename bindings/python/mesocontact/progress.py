"""Progress of the long commands (cg over snapshots, the figures, sweeps) on stderr: tqdm's bar on
a terminal; written to a file or a pipe (a log), a plain line at each tenth of the work instead of
a bar's carriage returns; nothing when quiet or for a single item."""
import sys
import time


class Progress:
    """Counts `n` items of work labelled `label`; step() after each (or k at once)."""

    def __init__(self, n, label, quiet=False, stream=None):
        self.n, self.label, self.k, self.t0 = n, label, 0, time.monotonic()
        self.stream = sys.stderr if stream is None else stream
        self.quiet = quiet or n < 2
        self._bar = None
        self._next_line = 0.1
        if not self.quiet and self.stream.isatty():
            from tqdm import tqdm

            self._bar = tqdm(total=n, desc=label, file=self.stream, leave=True)

    def step(self, k=1):
        self.k += k
        if self.quiet:
            return
        if self._bar is not None:
            self._bar.update(k)
            if self.k >= self.n:
                self._bar.close()
            return
        done = self.k / self.n
        if done >= self._next_line or self.k >= self.n:
            elapsed = time.monotonic() - self.t0
            eta = elapsed / self.k * (self.n - self.k)
            self.stream.write(f"{self.label}: {self.k}/{self.n} after {elapsed:.1f} s, {eta:.1f} s left\n")
            self.stream.flush()
            while self._next_line <= done:
                self._next_line += 0.1
