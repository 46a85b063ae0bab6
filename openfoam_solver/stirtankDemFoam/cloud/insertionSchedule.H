/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::insertionSchedule

Description
    The insertion batches of couplingProperties' insertion dictionary, each
    a LIGGGHTS fix (its command, the DEM step it inserts at, its bead count)
    that lives for one DEM run only: defined just before the run that
    reaches its step, dropped after it.

    Why not one fix in the script: LIGGGHTS 3.8 keeps a random stream per
    rank in an insertion fix, writes only rank 0's into a restart and gives
    rank r that state + r on reading it back; the insertion region's own
    stream is reset to the seed whenever the fix is set up. A resumed run
    thus inserted other beads than the uninterrupted one. A fix made fresh
    for its batch, with the batch's seed, draws the same numbers in both at
    any rank count: nothing it depends on crosses the checkpoint. Batches
    at or before the step a run starts from (a checkpoint's) are skipped.
    Dropping a batch's fix also spares LIGGGHTS its cost on every later run
    (LIGGGHTS alone, 62,904 beads, 100 x "run 10": 19.3 s CPU with a
    finished insertion fix, 12.2 s without).

    insertion
    {
        ins0 { step 5001; count 6290; command "fix ins0 all insert/..."; }
    }

SourceFiles
    insertionSchedule.C

\*---------------------------------------------------------------------------*/

#ifndef insertionSchedule_H
#define insertionSchedule_H

#include "dictionary.H"
#include "DynamicList.H"
#include "liggghtsBridge.H"

namespace Foam
{

class insertionSchedule
{
    struct batch
    {
        word fix;
        label step;
        label count;
        string command;
    };

    //- The batches after the step the run started from, in step order
    DynamicList<batch> batches_;

    //- [defined_, next_): the batches whose fixes the DEM run in progress
    //  holds; from next_ on: those still to come
    label defined_ = 0;
    label next_ = 0;

public:

    //- Read the batches; skip those at or before currentStep
    insertionSchedule(const dictionary& insertionDict, label currentStep);

    //- Define the fixes of the batches that enter in the DEM run of
    //  nSteps steps from currentStep (LIGGGHTS then sets up again)
    void defineDue(stirtank::LiggghtsBridge& dem, label currentStep, label nSteps);

    //- After the run: drop the fixes defineDue made, and log each batch
    //  against the beads LIGGGHTS holds (particlesBefore: before the run)
    void dropDone(stirtank::LiggghtsBridge& dem, label particlesBefore);
};

} // namespace Foam

#endif
