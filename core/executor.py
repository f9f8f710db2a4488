"""Run independent tasks (one per tile) serially or on a Dask cluster.

``scheduler=None`` runs the tasks one after another in this process. ``"local"`` starts a
``dask.distributed.LocalCluster`` of one single-threaded worker process per core (the
classifier in each uses one thread, so the cores are not oversubscribed); any other
string is the address of a running scheduler (``tcp://host:8786``), whose workers must
have Urban Ground installed. Results come back in task order whatever the order of
completion, so a distributed run writes exactly what the serial run writes.

Progress is reported as tasks finish; a ``Cancelled`` raised by the progress callback
cancels the tasks still queued or running.
"""
import os

from .errors import DependencyError, InputError
from .parallel import n_threads

__all__ = ["run_tasks", "LOCAL"]

#: the scheduler value that asks for a local cluster
LOCAL = "local"


def _single_threaded(func, *args):
    """Run *func* with the pipeline's thread pool limited to one thread (one task per core)."""
    os.environ["URBAN_GROUND_THREADS"] = "1"
    return func(*args)


def run_tasks(func, arg_lists, scheduler=None, progress=None, n_workers=None, task_progress=False):
    """``[func(*args) for args in arg_lists]``, serially or on Dask.

    Parameters
    ----------
    func : callable, importable by name (Dask pickles it by reference)
    arg_lists : list of tuples
    scheduler : None, ``"local"`` or a scheduler address
    progress : callable(float), optional; may raise ``Cancelled``
    n_workers : int, optional
        Workers of the local cluster (default: the cores this process may use).
    task_progress : bool
        Run serially, *func* takes a ``progress`` keyword and reports (and can be
        cancelled) inside each task.

    Returns
    -------
    list, the results in the order of *arg_lists*
    """
    arg_lists = [tuple(a) for a in arg_lists]
    n = len(arg_lists)
    if scheduler is None or scheduler == "":
        out = []
        for i, args in enumerate(arg_lists):
            if task_progress and progress:
                out.append(func(*args, progress=lambda f, i=i: progress((i + float(f)) / n)))
            else:
                out.append(func(*args))
            if progress:
                progress((i + 1) / n)
        return out
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError as exc:
        raise DependencyError("Running on a Dask cluster needs the Python package 'distributed' "
                              "(pip install 'dask[distributed]'); run without --scheduler instead.") from exc
    cluster = None
    if scheduler == LOCAL:
        workers = n_workers or n_threads()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
        wrapped, extra = _single_threaded, (func,)
    else:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"Cannot reach the Dask scheduler at '{scheduler}' ({exc}); start it "
                             f"(dask scheduler) or give another address.") from exc
        wrapped, extra = func, ()
    try:
        futures = [client.submit(wrapped, *extra, *args, pure=False) for args in arg_lists]
        position = {f.key: i for i, f in enumerate(futures)}
        out = [None] * n
        done = 0
        try:
            for fut in as_completed(futures):
                out[position[fut.key]] = fut.result()  # re-raises the task's own error
                done += 1
                if progress:
                    progress(done / n)
        except BaseException:
            client.cancel(futures)
            raise
        return out
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
