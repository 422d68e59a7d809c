"""How many CPUs the machine leaves idle while vsplot starts, from /proc/stat.

The first sample is taken when this module is first imported. cli/vsplot imports it before
matplotlib, pandas and numpy, so the window spans their imports (about half a second, this
process busy on one CPU) and measures the machine as vsplot finds it, not the 1-minute load
average, which still counts a sweep that has just ended.
"""
import os


def _cpu_times():
    """(idle, total) jiffies of all CPUs from /proc/stat, or None where there is none."""
    try:
        with open("/proc/stat", encoding="ascii") as f:
            v = [int(x) for x in f.readline().split()[1:9]]
    except (OSError, ValueError):
        return None
    return v[3] + v[4], sum(v)   # idle + iowait; user nice system idle iowait irq softirq steal


_AT_START = _cpu_times()


def idle_cpus():
    """CPUs left idle since the first sample (this process busy on one of them); where the
    window is under 10 jiffies per CPU or there is no /proc/stat, the CPUs less one and the
    1-minute load average."""
    n = os.cpu_count() or 1
    now = _cpu_times()
    if _AT_START and now and now[1] - _AT_START[1] >= 10 * n:
        return n * (now[0] - _AT_START[0]) / (now[1] - _AT_START[1])
    try:
        return max(0.0, n - 1 - os.getloadavg()[0])
    except OSError:
        return 0.0
