/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "insertionSchedule.H"
#include "error.H"

Foam::insertionSchedule::insertionSchedule
(
    const dictionary& insertionDict,
    const label currentStep
)
{
    label skipped = 0;
    label last = -1;
    for (const entry& e : insertionDict)
    {
        if (!e.isDict())
        {
            FatalIOErrorInFunction(insertionDict)
                << "insertion entry " << e.keyword() << " is not a batch"
                << " dictionary { step; count; command; } (a case written"
                << " by an older version: write it again)" << exit(FatalIOError);
        }
        const dictionary& d = e.dict();
        batch b{e.keyword(), d.get<label>("step"), d.get<label>("count"),
                d.get<string>("command")};
        if (b.step <= last)
        {
            FatalIOErrorInFunction(d)
                << "insertion batches out of step order at " << b.fix
                << exit(FatalIOError);
        }
        last = b.step;
        if (b.step <= currentStep)
        {
            ++skipped;
            continue;
        }
        pending_.append(b);
    }
    if (skipped)
    {
        Info<< "Insertion: " << skipped << " batch(es) before step "
            << currentStep << " already in, " << pending_.size()
            << " to come" << endl;
    }
}


bool Foam::insertionSchedule::defineDue
(
    stirtank::LiggghtsBridge& dem,
    const label currentStep,
    const label nSteps
)
{
    label i = 0;
    while (i < pending_.size() && pending_[i].step <= currentStep + nSteps)
    {
        // LIGGGHTS refuses a start at or before the current step
        if (pending_[i].step <= currentStep)
        {
            FatalErrorInFunction
                << "insertion batch " << pending_[i].fix << " at step "
                << pending_[i].step << " was missed (now at step "
                << currentStep << ")" << exit(FatalError);
        }
        dem.define(pending_[i].command);
        defined_.append(pending_[i]);
        ++i;
    }
    if (i)
    {
        // the batches are in step order: those defined are the first i
        SubList<batch> rest(pending_, pending_.size() - i, i);
        DynamicList<batch> left(rest);
        pending_.transfer(left);
    }
    return i > 0;
}


void Foam::insertionSchedule::dropDone
(
    stirtank::LiggghtsBridge& dem,
    const label particlesBefore
)
{
    if (defined_.empty())
    {
        return;
    }
    label asked = 0;
    for (const batch& b : defined_)
    {
        dem.unfix(b.fix);
        asked += b.count;
    }
    const label now = label(dem.nParticles());
    Info<< "Insertion:";
    for (const batch& b : defined_)
    {
        Info<< ' ' << b.fix << " (step " << b.step << ", " << b.count << ')';
    }
    Info<< ": " << now - particlesBefore << " of " << asked
        << " beads in, " << now << " held" << endl;
    if (now - particlesBefore < asked)
    {
        WarningInFunction
            << "the band took " << now - particlesBefore << " of " << asked
            << " beads (crowded: LIGGGHTS found no room for the rest)" << endl;
    }
    defined_.clear();
}
