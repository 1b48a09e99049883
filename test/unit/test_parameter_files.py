# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The one parameter-file reader (wing_model.interfaces.parameter_files).

rcl's key matching and precedence, nested names, typed one-line errors, and the callers that used
to match error text.
"""

from __future__ import annotations

import pytest
from wing_model.errors import ConfigError, UserError
from wing_model.interfaces import parameter_files as pf
from wing_model.interfaces.parameter_files import (
    flatten_parameters,
    fully_qualified_name,
    key_matches,
    nest_parameters,
    NoEntryForNode,
    ParameterFileError,
    ParameterFileMissing,
    ParameterFileStructureError,
    ParameterFileSyntaxError,
    ParameterFileUnreadable,
    parameters_for,
    params_files_in,
    read_parameter_file,
)
from wing_model.paths import config_file


def _file(tmp_path, text: str, name: str = 'p.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return path


# ---------------------------------------------------------------------------------------- matching


@pytest.mark.parametrize(
    'key, fqn, expected',
    [
        ('/**', '/gen', True),
        ('/**', '/a/b/gen', True),
        ('**', '/a/gen', True),  # relative: made absolute, still every node
        ('/**/gen', '/gen', True),
        ('/**/gen', '/a/gen', True),
        ('/**/gen', '/a/b/gen', True),
        ('/**/gen', '/gen2', False),
        ('/**/gen', '/a/gen/x', False),
        ('/**/gen', '/xgen', False),
        ('/ns/gen', '/ns/gen', True),
        ('/ns/gen', '/gen', False),
        ('/ns/gen', '/a/ns/gen', False),
        ('gen', '/gen', True),
        ('gen', '/ns/gen', False),  # relative = the root namespace
        ('ns/gen', '/ns/gen', True),
        ('/*/gen', '/a/gen', True),
        ('/*/gen', '/gen', False),
        ('/*/gen', '/a/b/gen', False),
        ('/ns/*', '/ns/x', True),
        ('/ns/*', '/ns/x/y', False),
        ('/ns/*', '/ns', False),
        ('/ns/**', '/ns/x/y', True),
        ('/ns/**', '/other/x', False),
        (
            '/ns/**',
            '/ns',
            True,
        ),  # rclpy's regex /ns(/\w+)* also matches the node named ns in the root
        ('*', '/x', True),
        ('*', '/a/x', False),
        ('/*', '/x', True),
        ('/**/*', '/x', True),
        ('/**/*', '/a/b/x', True),
    ],
)
def test_key_matching_follows_rclpy(key, fqn, expected):
    assert key_matches(key, fqn) is expected


def test_fully_qualified_name_and_plain_names():
    assert fully_qualified_name('gen') == '/gen'
    assert fully_qualified_name('gen', '') == fully_qualified_name('gen', '/') == '/gen'
    assert (
        fully_qualified_name('gen', 'robot')
        == fully_qualified_name('gen', '/robot/')
        == '/robot/gen'
    )
    assert fully_qualified_name('/abs/gen', '/robot') == '/abs/gen'
    assert key_matches('gen', 'gen') and not key_matches(
        '/ns/gen', 'gen'
    )  # a plain name is in the root
    with pytest.raises(ValueError, match='not a node name'):
        key_matches('/**', '/bad name')


# ----------------------------------------------------------------------------------------- reading


def test_nested_maps_are_dotted_names_and_nested_keys_are_namespaces(tmp_path):
    path = _file(
        tmp_path,
        '/**:\n  ros__parameters:\n    vehicle: {mass: 1.0, wing: {chord: 0.1}}\n'
        '    names: [a, b]\n'
        'robot:\n  gen:\n    ros__parameters: {rate: 360.0}\n'
        '  ros__parameters: {x: 1}\n'
        '/ns:\n  other:\n    ros__parameters: {y: 2}\n',
    )
    f = read_parameter_file(path)
    assert f.keys == ['/**', 'robot/gen', 'robot', '/ns/other']
    assert f.entries[0].parameters == {
        'vehicle.mass': 1.0,
        'vehicle.wing.chord': 0.1,
        'names': ['a', 'b'],
    }
    assert parameters_for([path], '/robot/gen') == {
        'vehicle.mass': 1.0,
        'vehicle.wing.chord': 0.1,
        'names': ['a', 'b'],
        'rate': 360.0,
    }
    assert (
        parameters_for([path], '/robot')['x'] == 1
        and parameters_for([path], '/ns/other')['y'] == 2
    )
    assert f.wildcard_parameters() == f.entries[0].parameters


def test_keys_keep_their_text(tmp_path):
    """
    Keys keep their text: rcl reads a key as written.

    PyYAML alone would make ``on`` a bool and ``1`` an int.
    """
    path = _file(tmp_path, '/**:\n  ros__parameters: {on: true, 1: x, a.b: 2}\n')
    assert read_parameter_file(path).entries[0].parameters == {'on': True, '1': 'x', 'a.b': 2}


def test_flatten_and_nest_are_inverse():
    nested = {'vehicle': {'mass': 1.0, 'wing': {'chord': 0.1}}, 'rate': 3}
    flat = flatten_parameters(nested)
    assert flat == {'vehicle.mass': 1.0, 'vehicle.wing.chord': 0.1, 'rate': 3}
    assert nest_parameters(flat) == nested


# -------------------------------------------------------------------------------------- precedence


def test_keys_apply_in_order_of_first_appearance_across_files(tmp_path):
    """
    Keys apply in order of their first appearance across files, as in rcl and rclpy.

    rcl's find_node keeps the first position of a key; rclpy applies matching keys in that order.
    """
    f1 = _file(
        tmp_path,
        '/**:\n  ros__parameters: {a: 1, b: 1, c: 1}\n/**/gen:\n  ros__parameters: {a: 2}\n',
        'f1.yaml',
    )
    f2 = _file(tmp_path, '/**:\n  ros__parameters: {a: 3, b: 3}\n', 'f2.yaml')
    f3 = _file(
        tmp_path,
        '/**/gen:\n  ros__parameters: {d: 1}\n/**:\n  ros__parameters: {d: 2}\n',
        'f3.yaml',
    )
    # /** first (f1), so /**/gen beats a later file's /**; f2 still overwrites /**'s own b
    assert parameters_for([f1, f2, f3], '/gen') == {'a': 2, 'b': 3, 'c': 1, 'd': 1}
    # /**/gen first (f3): /** comes after it and wins, even over f1's /**/gen a: 2
    assert parameters_for([f3, f1], '/gen') == {'a': 1, 'b': 1, 'c': 1, 'd': 2}
    assert parameters_for([f1, f2], '/other') == {'a': 3, 'b': 3, 'c': 1}


def test_later_file_overwrites_only_the_names_it_sets(tmp_path):
    base = _file(tmp_path, '/**/gen:\n  ros__parameters: {a: 1, v: {x: 1, y: 1}}\n', 'base.yaml')
    user = _file(tmp_path, '/**/gen:\n  ros__parameters: {v: {y: 2}}\n', 'user.yaml')
    assert parameters_for([base, user], '/gen') == {'a': 1, 'v.x': 1, 'v.y': 2}
    assert parameters_for([user, base], '/gen') == {'a': 1, 'v.x': 1, 'v.y': 1}


def test_relative_and_absolute_spellings_are_two_keys(tmp_path):
    path = _file(
        tmp_path,
        '/gen:\n  ros__parameters: {a: 1}\n/**:\n  ros__parameters: {a: 2}\n'
        'gen:\n  ros__parameters: {a: 3}\n',
    )
    assert read_parameter_file(path).keys == ['/gen', '/**', 'gen']
    assert parameters_for([path], '/gen') == {'a': 3}


def test_within_one_file_later_keys_win(tmp_path):
    path = _file(
        tmp_path,
        '/**/gen:\n  ros__parameters: {a: 1}\n/*:\n  ros__parameters: {a: 2}\n'
        '/ns/gen:\n  ros__parameters: {a: 3}\n',
    )
    assert parameters_for([path], '/gen') == {'a': 2}
    assert parameters_for([path], '/ns/gen') == {'a': 3}
    assert parameters_for([path], '/a/b/gen') == {'a': 1}


def test_no_matching_entry(tmp_path):
    path = _file(tmp_path, '/**/gen:\n  ros__parameters: {a: 1}\n')
    assert parameters_for([path], '/other') == {}  # what ROS does: nothing applies
    with pytest.raises(NoEntryForNode) as exc:
        parameters_for([path], 'other', required=True)
    assert exc.value.node == 'other' and isinstance(exc.value, ConfigError)
    assert (
        str(exc.value)
        == f"{path}: no entry for node 'other' (keys: /**/gen; '/**' would match every node)"
    )
    with pytest.raises(NoEntryForNode, match=r": no '/\*\*' entry; choose one of /\*\*/gen, b$"):
        read_parameter_file(
            _file(
                tmp_path,
                '/**/gen:\n  ros__parameters: {}\nb:\n  ros__parameters: {}\n',
                'two.yaml',
            )
        ).wildcard_parameters()


# ------------------------------------------------------------------------------------------ errors


@pytest.mark.parametrize(
    'text, error, words',
    [
        ('a: [1, 2\n', ParameterFileSyntaxError, ['invalid YAML at line 2']),
        (
            '/**:\n  ros__parameters:\n    a: &x 1\n    b: *x\n',
            ParameterFileSyntaxError,
            ['invalid YAML at line 4', 'aliases are not supported'],
        ),
        ('a: 1\n---\nb: 2\n', ParameterFileSyntaxError, ['invalid YAML at line 2']),
        ('', ParameterFileStructureError, ['expected a mapping of node names', 'an empty file']),
        (
            '- 1\n- 2\n',
            ParameterFileStructureError,
            ['expected a mapping of node names', 'a list'],
        ),
        (
            '/**: 3\n',
            ParameterFileStructureError,
            ["entry '/**' must be a mapping with a 'ros__parameters' mapping"],
        ),
        (
            '/**:\n  params: {}\n',
            ParameterFileStructureError,
            ["entry '/**' must be a mapping with a 'ros__parameters'"],
        ),
        (
            'gen:\n  rate: 3\n  ros__parameters: {}\n',
            ParameterFileStructureError,
            ["entry 'gen/rate' must be"],
        ),
        (
            '/**:\n  ros__parameters: 3\n',
            ParameterFileStructureError,
            ["'ros__parameters' must be a mapping", 'line 2'],
        ),
        (
            '/**:\n  ros__parameters:\n',
            ParameterFileStructureError,
            ['must be a mapping', 'got null'],
        ),
        ('ros__parameters: {a: 1}\n', ParameterFileStructureError, ['needs a node key above it']),
        (
            'gen-1:\n  ros__parameters: {}\n',
            ParameterFileStructureError,
            ["'gen-1' is not a node key", '/**/<node>'],
        ),
        (
            '1gen:\n  ros__parameters: {}\n',
            ParameterFileStructureError,
            ["'1gen' is not a node key"],
        ),
        (
            '/ns//gen:\n  ros__parameters: {}\n',
            ParameterFileStructureError,
            ["'/ns//gen' is not a node key"],
        ),
        ('/**/gen*:\n  ros__parameters: {}\n', ParameterFileStructureError, ['is not a node key']),
        (
            '/**:\n  ros__parameters:\n    a: [{b: 1}]\n',
            ParameterFileStructureError,
            ["parameter 'a' must be a value or a list of values", 'line 3'],
        ),
        ('? [a, b]\n: 1\n', ParameterFileStructureError, ['keys must be non-empty names']),
    ],
)
def test_structure_and_syntax_errors_are_typed_one_line_naming_the_file(
    tmp_path, text, error, words
):
    path = _file(tmp_path, text)
    with pytest.raises(error) as exc:
        read_parameter_file(path)
    message = str(exc.value)
    assert isinstance(exc.value, ParameterFileError) and isinstance(exc.value, ConfigError)
    assert message.startswith(f'{path}: ') and '\n' not in message and exc.value.path == path
    for word in words:
        assert word in message, message


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(ParameterFileMissing, match=r'nope\.yaml: file not found$'):
        read_parameter_file(tmp_path / 'nope.yaml')
    with pytest.raises(ParameterFileUnreadable, match=r': cannot read \(Is a directory\)$'):
        read_parameter_file(tmp_path)
    binary = tmp_path / 'b.yaml'
    binary.write_bytes(b'/**:\n  ros__parameters: {a: \xff}\n')
    with pytest.raises(ParameterFileUnreadable, match='not UTF-8'):
        read_parameter_file(binary)
    with pytest.raises(ParameterFileMissing):  # through the lookup as well
        parameters_for([tmp_path / 'nope.yaml'], '/gen')


# ----------------------------------------------------------------------------------- command lines


def test_params_files_in_command_lines():
    argv = [
        'prog',
        '--params-file',
        'not_ros.yaml',
        '--ros-args',
        '-r',
        '__node:=x',
        '--params-file',
        'a.yaml',
        '-p',
        'k:=1',
        '--params-file',
        'b.yaml',
        '--',
        '--params-file',
        'user.yaml',
        '--ros-args',
        '--params-file',
        'c.yaml',
        '--params-file',
    ]
    assert params_files_in(argv) == ['a.yaml', 'b.yaml', 'c.yaml']
    assert params_files_in([]) == []


# ----------------------------------------------------------------------------------------- callers


def test_config_reader_matches_node_keys_with_wildcards():
    """
    The config reader matches node keys with wildcards such as graph.yaml's ``/**/...``.

    The old config reader found no entry for ``kinematics_generator`` in graph.yaml.
    """
    from wing_model.config import load_parameter_file

    params = load_parameter_file(config_file('graph.yaml'), node='kinematics_generator')
    assert params['samples_per_message'] == 40 and params['sample_rate'] == 360.0
    assert (
        load_parameter_file(config_file('graph.yaml'), node='/robot/force_estimator')['medium']
        == 'air'
    )


def test_callers_rely_on_the_type_not_the_text(tmp_path, monkeypatch):
    """
    A file for other nodes only is fine to the structure checks.

    A broken one is one line naming it.
    """
    from wing_model.cli.launch import check_params_file

    others = _file(
        tmp_path, '/**/power_monitor:\n  ros__parameters: {power_limit: 40.0}\n', 'others.yaml'
    )
    assert check_params_file(str(others)) == others.resolve()
    broken = _file(tmp_path, '/**:\n  params: {}\n', 'broken.yaml')
    with pytest.raises(UserError) as exc:
        check_params_file(str(broken))
    assert str(exc.value).startswith(f"--params {str(broken)!r}: {broken}: entry '/**' must be")
    # the old code swallowed any error whose text held "no entry for node": now such an error is
    # raised
    monkeypatch.setattr(pf, '_node_level', _raise_no_entry)
    with pytest.raises(UserError, match='no entry for node'):
        check_params_file(str(others))


def _raise_no_entry(path, *args):
    raise NoEntryForNode(path, 'x', [])


def test_shipped_planner_takes_the_generator_chunking():
    """
    mission_planner.yaml sets no chunking.

    The generator's entry of the same files is the one place.
    """
    files = [config_file(n) for n in ('guillemot.yaml', 'graph.yaml', 'mission_planner.yaml')]
    planner = parameters_for(files, '/mission_planner')
    chunking = ('sample_rate', 'samples_per_message', 'max_chunks_in_flight')
    assert not set(chunking) & set(planner)
    generator = parameters_for(files, '/kinematics_generator')
    assert {k: generator[k] for k in chunking} == {
        'sample_rate': 360.0,
        'samples_per_message': 40,
        'max_chunks_in_flight': 8,
    }


# ----------------------------------------------------------------------------------- against rclpy


def test_same_result_as_rclpy(tmp_path):
    """
    The rules above, checked against the installed rcl/rclpy.

    One in-process node per case, no spinning.
    """
    rclpy = pytest.importorskip('rclpy')
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    f1 = _file(
        tmp_path,
        '/**:\n  ros__parameters: {a: 1, b: 1, c: 1}\n'
        '/**/gen:\n  ros__parameters: {a: 2, nest: {x: 1, y: {z: 2}}}\n',
        'f1.yaml',
    )
    f2 = _file(tmp_path, '/**:\n  ros__parameters: {a: 3, b: 3}\n', 'f2.yaml')
    f3 = _file(
        tmp_path,
        '/**/gen:\n  ros__parameters: {d: 1}\n/**:\n  ros__parameters: {d: 2}\n',
        'f3.yaml',
    )
    f4 = _file(
        tmp_path,
        'ns:\n  gen:\n    ros__parameters: {e: 1}\n/ns/**:\n  ros__parameters: {f: 1}\n'
        '/*/gen:\n  ros__parameters: {g: 1}\ngen:\n  ros__parameters: {h: 1}\n'
        "'*':\n  ros__parameters: {i: 1}\n",
        'f4.yaml',
    )
    cases = [
        ('gen', '/', [f1, f2, f3]),
        ('gen', '/', [f3, f1]),
        ('gen', '/ns', [f4]),
        ('gen', '/', [f4]),
        ('ns', '/', [f4]),
        ('gen', '/a/b', [f4, f1]),
    ]
    for name, namespace, files in cases:
        args = ['--ros-args'] + [x for f in files for x in ('--params-file', str(f))]
        context = rclpy.Context()
        rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
        try:
            node = Node(
                name,
                namespace=namespace,
                context=context,
                start_parameter_services=False,
                enable_rosout=False,
                automatically_declare_parameters_from_overrides=True,
            )
            ros = {
                k: p.value
                for k, p in node.get_parameters_by_prefix('').items()
                if k not in ('use_sim_time', 'start_type_description_service')
            }
            node.destroy_node()
        finally:
            rclpy.shutdown(context=context)
        assert parameters_for(files, fully_qualified_name(name, namespace)) == ros, (
            name,
            namespace,
            files,
        )
