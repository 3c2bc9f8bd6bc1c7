"""Progress of a long run: a tqdm bar on a terminal, plain log lines otherwise."""

import logging
import sys
import time

from tqdm import tqdm

log = logging.getLogger("granacoustics")


class Progress:
    """Progress towards `total` (in `unit`); `quiet` or no terminal: a log line per `note`."""

    def __init__(self, total, unit, description, quiet=False, start=0.0, show=True):
        self.show = show  # false: no bar and no lines (an MPI rank other than the writer)
        self.quiet = quiet or not sys.stderr.isatty() or not show
        self.total, self.unit, self.description = total, unit, description
        self.done, self.started = start, time.perf_counter()
        self.bar = (
            None
            if self.quiet
            else tqdm(
                total=total,
                initial=start,
                desc=description,
                unit=unit,
                bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} {unit} [{elapsed}<{remaining}{postfix}]",
            )
        )
        if self.quiet and not logging.getLogger().handlers:
            logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", stream=sys.stderr)

    def update(self, done, **postfix):
        if self.bar is not None:
            self.bar.update(done - self.done)
            self.bar.set_postfix(postfix, refresh=False)
        self.done = done

    def log(self, message):
        """A line in plain mode only: routine milestones the bar already shows."""
        if self.bar is None:
            self.note(message)

    def note(self, message):
        if not self.show:
            return
        if self.bar is not None:
            self.bar.write(message)
        else:
            elapsed = time.perf_counter() - self.started
            log.info(
                "%s: %s (%.3g/%.3g %s, %.0f s)", self.description, message, self.done, self.total, self.unit, elapsed
            )

    def close(self):
        if self.bar is not None:
            self.bar.close()
