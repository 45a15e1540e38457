"""Simulator, controller and evaluator of hrbr_fuzzy_nav in one launch (full ROS 2 installs).

    ros2 launch hrbr_fuzzy_nav sim_closed_loop.launch.py course:=course2_c law:=hrbr_fuzzy \
        model:=dynamic lockstep:=true

Also: ``vehicle_config:=config/kinematic_real.yaml`` (a calibrated preset, with the matching
``model``), ``fis_file:=config/fuzzy/hrbr_tuned.fis``, and a robot started away from the course
with the course placed at it: ``sim_course:='' initial_x:=5.0 initial_y:=-3.0 initial_yaw:=2.0
course_frame:=start_pose`` (``sim_course`` empty: the simulator starts at ``initial_*`` instead
of the course's start).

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
    course_frame = LaunchConfiguration('course_frame')
    evaluator = Node(
        package='hrbr_fuzzy_nav',
        executable='hrbr_evaluator',
        name='hrbr_evaluator',
        output='screen',
        parameters=[{'course': course, 'law': law, 'plot': True, 'course_frame': course_frame}],
    )
    return LaunchDescription(
        [
            DeclareLaunchArgument('course', default_value='course2_c'),
            DeclareLaunchArgument('law', default_value='hrbr_fuzzy'),
            DeclareLaunchArgument('model', default_value='dynamic'),
            DeclareLaunchArgument('lockstep', default_value='true'),
            DeclareLaunchArgument('real_time_factor', default_value='0.0'),
            DeclareLaunchArgument('vehicle_config', default_value=''),
            DeclareLaunchArgument('fis_file', default_value=''),
            DeclareLaunchArgument('course_frame', default_value='odom'),
            DeclareLaunchArgument('sim_course', default_value=course),
            DeclareLaunchArgument('initial_x', default_value='0.0'),
            DeclareLaunchArgument('initial_y', default_value='0.0'),
            DeclareLaunchArgument('initial_yaw', default_value='0.0'),
            evaluator,
            Node(
                package='hrbr_fuzzy_nav',
                executable='hrbr_controller',
                name='hrbr_controller',
                output='screen',
                parameters=[
                    {
                        'course': course,
                        'law': law,
                        'fis_file': LaunchConfiguration('fis_file'),
                        'course_frame': course_frame,
                    }
                ],
            ),
            Node(
                package='hrbr_fuzzy_nav',
                executable='jackal_sim',
                name='jackal_sim',
                output='screen',
                parameters=[
                    {
                        'course': LaunchConfiguration('sim_course'),
                        'model': LaunchConfiguration('model'),
                        'vehicle_config': LaunchConfiguration('vehicle_config'),
                        **{
                            name: ParameterValue(LaunchConfiguration(name), value_type=float)
                            for name in ('initial_x', 'initial_y', 'initial_yaw')
                        },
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
