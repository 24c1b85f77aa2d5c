/* hands: the command-line program. One file per subcommand; this one only dispatches. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct command {
    const char *name;
    cli_command_fn fn;
    const char *summary;
} command;

static const command commands[] = {
    {"model", cli_cmd_model, "print the hand model (DH table, limits, lengths, reach), or build one from a rig"},
    {"fk", cli_cmd_fk, "forward kinematics of one finger or the thumb"},
    {"ik", cli_cmd_ik, "inverse kinematics: place a fingertip"},
    {"arm-ik", cli_cmd_arm_ik, "inverse kinematics of the arm for a palm pose"},
    {"arm-fk", cli_cmd_arm_fk, "forward kinematics of the arm: palm, elbow, wrist"},
    {"mesh-info", cli_cmd_mesh_info, "import a mesh and report its geometry"},
    {"posture", cli_cmd_posture, "system postures, the posture library, group control, rig import"},
    {"classify", cli_cmd_classify, "classify an object as a primitive; with a scene, its surfaces"},
    {"grasp", cli_cmd_grasp, "the main job: plan, approach, preshape, close on the mesh, hold; glTF, BVH and JSON"},
    {"plan", cli_cmd_plan, "the grasp candidates, the tests that reject them, the chosen grasp and preshape"},
    {"validate", cli_cmd_validate, "does a grasp hold? the six-direction MuJoCo test and Q1 of a grasp report or a scene"},
    {"eval", cli_cmd_eval, "plan, grasp and validate every mesh file in a folder: rates, Q1, penetration, failures"},
    {"render", cli_cmd_render, "pictures of a .glb or a scene: views side by side, PNG frames, video"},
};

const char *cli_about(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(name, commands[i].name))
            return commands[i].summary;
    return NULL;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: hands COMMAND [options] [--json]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n'hands COMMAND --help' shows a command's options.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return CLI_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("hands %s\n", HANDS_VERSION_STRING);
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "hands: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CLI_EXIT_USAGE;
}
