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
        batches_.append(b);
    }
    if (skipped)
    {
        Info<< "Insertion: " << skipped << " batch(es) before step "
            << currentStep << " already in, " << batches_.size()
            << " to come" << endl;
    }
}


void Foam::insertionSchedule::defineDue
(
    stirtank::LiggghtsBridge& dem,
    const label currentStep,
    const label nSteps
)
{
    defined_ = next_;
    while (next_ < batches_.size() && batches_[next_].step <= currentStep + nSteps)
    {
        const batch& b = batches_[next_];
        // LIGGGHTS refuses a start at or before the current step
        if (b.step <= currentStep)
        {
            FatalErrorInFunction
                << "insertion batch " << b.fix << " at step " << b.step
                << " was missed (now at step " << currentStep << ")"
                << exit(FatalError);
        }
        dem.define(b.command);
        ++next_;
    }
}


void Foam::insertionSchedule::dropDone
(
    stirtank::LiggghtsBridge& dem,
    const label particlesBefore
)
{
    if (defined_ == next_)
    {
        return;
    }
    const SubList<batch> done(batches_, next_ - defined_, defined_);
    label asked = 0;
    for (const batch& b : done)
    {
        dem.unfix(b.fix);
        asked += b.count;
    }
    const label now = label(dem.nParticles());
    Info<< "Insertion:";
    for (const batch& b : done)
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
    defined_ = next_;
}
