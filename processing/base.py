"""A small base class shared by the Urban Ground algorithms."""
from qgis.core import QgsProcessingAlgorithm, QgsProcessingException
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from ..core.deps import install_hint, missing_dependencies
from .provider import ICON_PATH

__all__ = ["UrbanGroundAlgorithm", "core_call", "progress_callback", "strip_parameters",
           "read_strip_parameters", "worker_parameter"]


class UrbanGroundAlgorithm(QgsProcessingAlgorithm):
    """Common behaviour: translation, icon, dependency check, fresh instances.

    Subclasses keep no state between runs: everything a run needs is read from the
    parameters inside ``processAlgorithm``.
    """

    #: import names of the packages the algorithm needs (checked by canExecute)
    REQUIRES = ("numpy", "laspy", "lazrs", "pyproj")
    #: toolbox group: (id, display name)
    GROUP = ("data", "Data")

    def group(self):
        return self.tr(self.GROUP[1])

    def groupId(self):  # noqa: N802
        return self.GROUP[0]

    def tr(self, text):
        return QCoreApplication.translate(type(self).__name__, text)

    def createInstance(self):  # noqa: N802
        return type(self)()

    def icon(self):
        return QIcon(ICON_PATH)

    def canExecute(self):  # noqa: N802
        missing = missing_dependencies(self.REQUIRES)
        if missing:
            return False, install_hint(missing)
        return True, ""


def progress_callback(feedback, start=0.0, end=100.0):
    """A ``progress(fraction)`` function for core code that reports to *feedback*.

    It maps 0-1 onto *start*-*end* percent and raises ``Cancelled`` once the user pressed
    Cancel, so core loops stop at the next report.
    """
    from ..core.errors import Cancelled

    def progress(fraction):
        if feedback is None:
            return
        if feedback.isCanceled():
            raise Cancelled("cancelled by the user")
        feedback.setProgress(start + (end - start) * float(fraction))

    return progress


def core_call(func, *args, **kwargs):
    """Call core *func*; turn the errors a user can act on into QgsProcessingException."""
    from ..core.errors import Cancelled, UrbanGroundError

    # The message is taken out and the exception dropped before raising: a chained
    # traceback would keep the core's frames (and native laspy/open3d objects) alive
    # until interpreter shutdown, where 3.22's qgis_process then crashes freeing them.
    message = None
    try:
        return func(*args, **kwargs)
    except Cancelled:
        message = QCoreApplication.translate("UrbanGround", "Cancelled: no output was written.")
    except UrbanGroundError as exc:
        message = str(exc)
    raise QgsProcessingException(message)


def strip_parameters(alg, strip_key, scheduler_key):
    """The two advanced parameters for large files: strip width (m) and a Dask scheduler."""
    from qgis.core import QgsProcessingParameterDefinition, QgsProcessingParameterNumber, QgsProcessingParameterString

    width = QgsProcessingParameterNumber(strip_key, alg.tr("Strip width for large files (m; 0: the whole file "
                                                           "at once)"),
                                         type=QgsProcessingParameterNumber.Type.Double, defaultValue=0.0,
                                         minValue=0.0)
    scheduler = QgsProcessingParameterString(scheduler_key, alg.tr("Dask scheduler address (tcp://host:8786)"),
                                             optional=True)
    for p in (width, scheduler):
        p.setFlags(p.flags() | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
    return [width, scheduler]


def read_strip_parameters(alg, parameters, context, strip_key, scheduler_key):
    """(strip width in m or None, scheduler address or None) from *parameters*."""
    width = alg.parameterAsDouble(parameters, strip_key, context)
    scheduler = (alg.parameterAsString(parameters, scheduler_key, context) or "").strip() or None
    if scheduler == "local":
        # a local cluster would start its workers with QGIS's own executable
        raise QgsProcessingException(alg.tr("Inside QGIS give the address of a running Dask scheduler "
                                            "(tcp://host:8786); 'local' works from the command line."))
    return (width if width > 0 else None), scheduler


def worker_parameter(alg, key):
    """Advanced switch: run the classification in a separate process (on by default)."""
    from qgis.core import QgsProcessingParameterBoolean, QgsProcessingParameterDefinition

    p = QgsProcessingParameterBoolean(key, alg.tr("Classify in a separate process (a crash of a native "
                                                  "library then cannot close QGIS)"), defaultValue=True)
    p.setFlags(p.flags() | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
    return p
