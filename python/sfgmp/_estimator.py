"""scikit-learn's estimator protocol on ``HilbertMap2D`` / ``HilbertMap3D``.

The maps are the compiled classes (so planners, metrics and files take them as they are); this
module adds the Python half of the protocol that scikit-learn inspects: an ``__init__`` whose
signature lists every ``HilbertMapOptions`` field as a keyword parameter, ``get_params`` /
``set_params`` that hand back the very objects they were given (``sklearn.base.clone`` checks
identity), ``fit`` / ``partial_fit`` returning ``self``, ``predict_proba`` / ``predict`` /
``decision_function`` / ``score``, the estimator tags and pickling (a fitted map as its .hmap
bytes, so joblib's worker processes receive it). The training and the queries are the
C++ ones; scikit-learn itself is not needed (``__sklearn_tags__`` imports it only when
scikit-learn asks).
"""

import copy as _copy
import inspect

import numpy as np

from . import _core

_PARAMS = tuple(field[0] for field in _core.HilbertMapOptions.FIELDS)


def _plain(value):
    """An option value as a parameter: enum members by name ("sparse"), the rest as they are."""
    if hasattr(type(value), "__members__") and hasattr(value, "name"):
        return value.name
    return value


_DEFAULTS = {name: _plain(getattr(_core.HilbertMapOptions(), name)) for name in _PARAMS}


def _unknown(owner, names, error):
    """Raises `error` naming the first unknown parameter and the closest known one."""
    for name in names:
        if name not in _DEFAULTS:
            raise error(f"{owner}: unknown parameter '{name}'"
                        f"{_core.did_you_mean(name, list(_PARAMS))}; the parameters are the "
                        f"fields of HilbertMapOptions: {', '.join(_PARAMS)}")


def _points(X, what="X"):
    """The (N, D) points of an array or a dataset; a 1-D X is refused as scikit-learn does."""
    if isinstance(X, (_core.Dataset2D, _core.Dataset3D)):
        return X.points
    shape = np.shape(X)
    if len(shape) != 2:
        raise ValueError(f"{what} must be a 2-D array (N, D) of points, got shape {shape}; "
                         "reshape one point x as [x]")
    return X


def _restore(cls, params, data, state):
    """Unpickles an estimator: ``cls(**params)``, then the fitted map from its .hmap bytes."""
    estimator = cls(**params)
    if data is not None:
        estimator._load_bytes(data)
    estimator.__dict__.update(state)
    return estimator


def _install(cls):
    cpp_init = cls.__init__
    cpp_copy = cls.copy
    dim = cls.dimension
    name = cls.__name__

    def __init__(self, **params):
        _unknown(f"{name}()", params, TypeError)
        given = {**_DEFAULTS, **params}
        cpp_init(self, _core.HilbertMapOptions(**given))
        self.__dict__["_params"] = given  # as given: sklearn's clone checks identity

    __init__.__signature__ = inspect.Signature(
        [inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)]
        + [inspect.Parameter(p, inspect.Parameter.KEYWORD_ONLY, default=_DEFAULTS[p])
           for p in _PARAMS])
    __init__.__doc__ = (f"An unfitted {name} estimator: any HilbertMapOptions field by "
                        "keyword (see help(sfgmp.HilbertMapOptions)).")

    def _stored(self):
        params = self.__dict__.get("_params")
        if params is None:  # a map made in C++ (fit_new, load_map, ...): its own options
            options = self.options
            params = {p: _plain(getattr(options, p)) for p in _PARAMS}
            self.__dict__["_params"] = params
        return params

    def get_params(self, deep=True):
        """The estimator's parameters (the HilbertMapOptions fields) as a dict."""
        return dict(_stored(self))

    def set_params(self, **params):
        """Sets parameters by name (used by the next fit); returns self.

        Raises ValueError for an unknown name (naming the closest one) or a value out of range.
        """
        _unknown(f"{name}.set_params", params, ValueError)
        merged = {**_stored(self), **params}
        _core.HilbertMapOptions(**merged).validate()
        self.__dict__["_params"] = merged
        return self

    def options_from_params(self):
        """HilbertMapOptions of the current parameters (what fit uses)."""
        options = _core.HilbertMapOptions(**_stored(self))
        options.validate()
        return options

    def _learned(self, X, y):
        labels = X.labels if y is None and hasattr(X, "labels") else y
        free = -1 if labels is not None and np.any(np.asarray(labels) == -1) else 0
        self.__dict__["classes_"] = np.array([free, 1])
        self.__dict__["n_features_in_"] = dim

    def fit(self, X, y=None, scan=None):
        """Trains the map in place on (X, y) and returns it (scikit-learn's fit).

        Builds features and bounds for the data (the bounding box grown by `margin`) and runs
        `epochs` SGD epochs: a map fitted twice is the second fit, not a continuation.

        Parameters
        ----------
        X : array_like, shape (N, D), or DatasetND (then y stays None)
        y : array_like, shape (N,)
            1 = occupied, 0 or -1 = free.
        scan : array_like of int, shape (N,), optional

        Returns
        -------
        self
        """
        self._fit(options_from_params(self), X, y, scan)
        _learned(self, X, y)
        return self

    def partial_fit(self, X, y=None, scan=None, classes=None):
        """One streaming SGD pass over a batch (e.g. one scan); returns self.

        On a map not fitted yet, the first batch decides the features and the bounds (its
        bounding box grown by `margin`); later batches continue the step-size schedule.
        `classes` is accepted for scikit-learn's incremental API and ignored (the classes are
        always free and occupied).
        """
        if not self.fitted:
            dataset = isinstance(X, (_core.Dataset2D, _core.Dataset3D))
            self._start(options_from_params(self), X if dataset else _points(X), y)
            _learned(self, X, y)
        self._partial_fit(X, y, scan)
        return self

    def predict_proba(self, X):
        """(N, 2) array: column 0 P(free) = 1 - p(x), column 1 P(occupied) = p(x)."""
        p = np.asarray(self.occupancy(_points(X)))
        return np.column_stack([1.0 - p, p])

    def predict(self, X):
        """The label of each point: classes_[1] (occupied) where p(x) > 0.5, else classes_[0]."""
        p = np.asarray(self.occupancy(_points(X)))
        classes = self.__dict__.get("classes_", np.array([0, 1]))
        return classes[(p > 0.5).astype(int)]

    def decision_function(self, X):
        """The logit w^T phi(x) of each point, shape (N,): > 0 means occupied."""
        return np.asarray(self.logit(_points(X)))

    def score(self, X, y, sample_weight=None):
        """Accuracy of predict(X) against y (labels 1 / 0 / -1), as scikit-learn classifiers."""
        if sample_weight is not None:
            raise ValueError(f"{name}.score takes no sample_weight")
        return _core.accuracy(self.occupancy(_points(X)), y)

    def __sklearn_tags__(self):
        from sklearn.utils import ClassifierTags, InputTags, Tags, TargetTags

        return Tags(estimator_type="classifier", target_tags=TargetTags(required=True),
                    classifier_tags=ClassifierTags(multi_class=False),
                    input_tags=InputTags(two_d_array=True))

    def __sklearn_is_fitted__(self):
        return self.fitted

    def __repr__(self):
        if self.fitted:
            return self._summary()
        changed = [f"{p}={v!r}" for p, v in _stored(self).items() if v != _DEFAULTS[p]]
        return f"{name}({', '.join(changed)})"

    def map_copy(self):
        new = cpp_copy(self)
        new.__dict__.update({k: _copy.copy(v) for k, v in self.__dict__.items()})
        return new

    def __deepcopy__(self, memo):
        new = cpp_copy(self)
        new.__dict__.update(_copy.deepcopy(self.__dict__, memo))
        return new

    def __reduce__(self):
        """Pickles the parameters and, when fitted, the map as its .hmap file bytes (the same
        features, weights, bounds and step count: identical predictions after a round trip)."""
        state = {k: v for k, v in self.__dict__.items() if k != "_params"}
        data = self._to_bytes() if self.fitted else None
        return (_restore, (type(self), dict(_stored(self)), data, state))

    map_copy.__doc__ = "A deep copy of the map and its parameters."
    members = dict(__init__=__init__, get_params=get_params, set_params=set_params,
                   fit=fit, partial_fit=partial_fit, predict_proba=predict_proba,
                   predict=predict, decision_function=decision_function, score=score,
                   __sklearn_tags__=__sklearn_tags__,
                   __sklearn_is_fitted__=__sklearn_is_fitted__, __repr__=__repr__,
                   copy=map_copy, __copy__=map_copy, __deepcopy__=__deepcopy__,
                   __reduce__=__reduce__,
                   options_from_params=options_from_params)
    for key, value in members.items():
        if callable(value) and key != "__init__":
            value.__qualname__ = f"{name}.{key}"
        setattr(cls, key, value)
    cls._estimator_type = "classifier"


_install(_core.HilbertMap2D)
_install(_core.HilbertMap3D)
