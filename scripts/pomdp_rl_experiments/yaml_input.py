"""YAML a user gives (experiment files, options on a command line), read strictly: a map that
gives a key twice is refused naming the key and its lines. (PyYAML, like yaml-cpp, would keep
the last one silently, so a stray copy of `base:` or `steps:` would change a study without a word.)"""

import yaml


class _UniqueKeyLoader(yaml.SafeLoader):
    pass


def _construct_mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            continue  # an unhashable key: SafeLoader refuses it itself
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"key {key!r} is given twice (lines {seen[key] + 1} and {key_node.start_mark.line + 1}); "
                            "give each key once", key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def load(text):
    """yaml.safe_load, but a repeated key in any map raises yaml.YAMLError naming it."""
    return yaml.load(text, Loader=_UniqueKeyLoader)
