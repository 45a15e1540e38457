"""Simulator, controller and evaluator of hrbr_fuzzy_nav in one launch (full ROS 2 installs).

    ros2 launch hrbr_fuzzy_nav sim_closed_loop.launch.py course:=course2_c law:=hrbr_fuzzy \
        model:=dynamic lockstep:=true

The same three executables that ``hrbr-nav closed-loop`` starts as processes; the run ends when
the evaluator has scored the bag (``runs/<course>_<law>_<time>/score.json``).
"""

from __future__ import annotations

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments and the three nodes; shut down when the evaluator exits."""
    course = LaunchConfiguration('course')
    law = LaunchConfiguration('law')
    evaluator = Node(
        package='hrbr_fuzzy_nav',
        executable='hrbr_evaluator',
        name='hrbr_evaluator',
        output='screen',
        parameters=[{'course': course, 'law': law, 'plot': True}],
    )
    return LaunchDescription(
        [
            DeclareLaunchArgument('course', default_value='course2_c'),
            DeclareLaunchArgument('law', default_value='hrbr_fuzzy'),
            DeclareLaunchArgument('model', default_value='dynamic'),
            DeclareLaunchArgument('lockstep', default_value='true'),
            DeclareLaunchArgument('real_time_factor', default_value='0.0'),
            evaluator,
            Node(
                package='hrbr_fuzzy_nav',
                executable='hrbr_controller',
                name='hrbr_controller',
                output='screen',
                parameters=[{'course': course, 'law': law}],
            ),
            Node(
                package='hrbr_fuzzy_nav',
                executable='jackal_sim',
                name='jackal_sim',
                output='screen',
                parameters=[
                    {
                        'course': course,
                        'model': LaunchConfiguration('model'),
                        'lockstep': ParameterValue(
                            LaunchConfiguration('lockstep'), value_type=bool
                        ),
                        'real_time_factor': ParameterValue(
                            LaunchConfiguration('real_time_factor'), value_type=float
                        ),
                        'wait_for_subscribers': 2,
                    }
                ],
            ),
            RegisterEventHandler(
                OnProcessExit(target_action=evaluator, on_exit=[EmitEvent(event=Shutdown())])
            ),
        ]
    )
