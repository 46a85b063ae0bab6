/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "addedMassCoupling.H"
#include "error.H"

Foam::addedMassCoupling::addedMassCoupling
(
    const dictionary& dict,
    const vector& g,
    const bool implicitParticles
)
:
    rhoP_(dict.get<scalar>("particleDensity")),
    g_(g),
    implicitParticles_(implicitParticles)
{
    if (rhoP_ <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "particleDensity " << rhoP_ << " must be > 0 [kg/m3]"
            << exit(FatalIOError);
    }
}


void Foam::addedMassCoupling::beginStep(const label maxTag)
{
    if (valid_.size() != maxTag)
    {
        xPrev_.setSize(maxTag, Zero);
        KPrev_.setSize(maxTag, Zero);
        UfPrev_.setSize(maxTag, Zero);
        FPrev_.setSize(maxTag, Zero);
        RPrev_.setSize(maxTag, Zero);
        valid_.setSize(maxTag, false);
        seen_.setSize(maxTag, false);
    }
    seenNow_.clear();
}


void Foam::addedMassCoupling::endStep()
{
    // A bead not held here this step has no state here any more (only beads
    // held at the last step can have one)
    for (const label i : seenBefore_)
    {
        valid_[i] = valid_[i] && seen_[i];
    }
    for (const label i : seenNow_)
    {
        seen_[i] = false;
    }
    seenBefore_.transfer(seenNow_);
}


Foam::vector Foam::addedMassCoupling::restForce
(
    const particleSample& s,
    const scalar m,
    const scalar dt
) const
{
    const label i = s.index;
    if (!valid_[i])
    {
        return m*g_;
    }
    // The DEM's mean velocity over the last step: the implicit drag relaxes v
    // within the step, so v at its start would misjudge the drag applied. A
    // displacement a diameter off the trapezoidal one is a jump across a
    // periodic boundary: no estimate then
    const vector vPrev = s.v - s.dvdt*dt;
    const vector disp = s.x - xPrev_[i];
    if (mag(disp - 0.5*(s.v + vPrev)*dt) > s.d)
    {
        return m*g_;
    }
    const vector vMean = implicitParticles_ ? disp/dt : vPrev;
    const vector fluidApplied = KPrev_[i]*(UfPrev_[i] - vMean) + FPrev_[i];
    return m*s.dvdt - fluidApplied;
}


Foam::addedMassCoupling::split Foam::addedMassCoupling::apply
(
    const particleSample& s,
    const scalar K,
    const vector& F,
    const vector& FReaction,
    const scalar ma,
    const vector& ddtU,
    const scalar dt
)
{
    const scalar m = rhoP_*s.volume();
    const scalar sm = m/(m + ma);
    const vector Rnow = restForce(s, m, dt);
    const vector R = valid_[s.index] ? 0.5*(Rnow + RPrev_[s.index]) : Rnow;
    RPrev_[s.index] = Rnow;

    split out;
    out.K = sm*K;
    out.F = sm*F - (1 - sm)*R;
    // The fluid takes -(K'(U - v) + F') less the forces it carries itself
    // (model A's whole pressure-gradient force F - FReaction: its -eps grad p
    // holds it), and the added mass's local dU/dt on its diagonal
    out.FReacting = out.F - (F - FReaction);
    out.FReaction = out.FReacting - sm*ma*ddtU;
    out.Kfluid = sm*ma/dt;

    const label i = s.index;
    xPrev_[i] = s.x;
    KPrev_[i] = out.K;
    UfPrev_[i] = s.Uf;
    FPrev_[i] = out.F;
    valid_[i] = true;
    if (!seen_[i])
    {
        seen_[i] = true;
        seenNow_.append(i);
    }
    return out;
}
