/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::stabilityMonitor

Description
    Watches a run while it goes and stops it within one coupling step when
    it leaves the range where its numbers mean anything: non-finite
    particle or fluid state, lost particles, a raw void fraction below the
    critical bound, a Courant number above the limit. The first failure is
    kept with its figures and written as JSON (divergence.json in the case)
    for the Python side and for the user.

    couplingProperties (or system/stabilityChecks when run without DEM):
        checks
        {
            maxCourant          1;      // interstitial, 0.5 sum|phi/eps|/V dt
            minVoidfraction     0.05;   // raw, before smoothing and bounding
            maxLostParticles    0;
        }

\*---------------------------------------------------------------------------*/

#ifndef stabilityMonitor_H
#define stabilityMonitor_H

#include "fvCFD.H"
#include "OFstream.H"

namespace Foam
{

class stabilityMonitor
{
    scalar maxCourant_;
    scalar minVoidfraction_;
    label maxLost_;

    bool failed_;
    word criterion_;
    scalar value_;
    scalar limit_;
    string advice_;
    scalar time_;

    void fail
    (
        const word& criterion,
        const scalar value,
        const scalar limit,
        const string& advice,
        const scalar t
    )
    {
        if (failed_)
        {
            return;
        }
        failed_ = true;
        criterion_ = criterion;
        value_ = value;
        limit_ = limit;
        advice_ = advice;
        time_ = t;
    }

public:

    explicit stabilityMonitor(const dictionary& dict)
    :
        maxCourant_(dict.subOrEmptyDict("checks").getOrDefault<scalar>("maxCourant", 1)),
        minVoidfraction_
        (
            dict.subOrEmptyDict("checks").getOrDefault<scalar>("minVoidfraction", 0.05)
        ),
        maxLost_(dict.subOrEmptyDict("checks").getOrDefault<label>("maxLostParticles", 0)),
        failed_(false),
        criterion_(),
        value_(0),
        limit_(0),
        advice_(),
        time_(0)
    {}

    bool failed() const
    {
        return failed_;
    }

    //- Judge the particle side of a coupling step (global figures)
    void checkParticles
    (
        const label nNonFinite,
        const label nLost,
        const scalar rawMinVoidfraction,
        const scalar t
    )
    {
        if (nNonFinite > 0)
        {
            fail
            (
                "particleNotFinite", nNonFinite, 0,
                "particle positions or velocities became NaN/Inf: reduce the DEM"
                " time step (Rayleigh/Hertz limits) or the coupling interval",
                t
            );
        }
        if (nLost > maxLost_)
        {
            fail
            (
                "lostParticles", nLost, maxLost_,
                "particles left the fluid mesh: check that the LIGGGHTS walls"
                " match the mesh boundary and that particles are not too fast"
                " for the DEM step",
                t
            );
        }
        if (rawMinVoidfraction < minVoidfraction_)
        {
            fail
            (
                "voidfractionBelowBound", rawMinVoidfraction, minVoidfraction_,
                "cells are too small for the particles (thesis Eq. 25): coarsen"
                " the mesh, use the divided void fraction model, or smoothing",
                t
            );
        }
    }

    //- Judge a field inside the fluid step (after each pressure solve):
    //  true if finite; else the run stops before NaN reaches anything else
    template<class Type>
    bool checkFinite
    (
        const GeometricField<Type, fvPatchField, volMesh>& f,
        const scalar t
    )
    {
        const scalar s = gSum(mag(f.primitiveField()));
        if (std::isfinite(s))
        {
            return true;
        }
        fail
        (
            "fluidNotFinite", 1, 0,
            "the " + f.name() + " solve gave NaN/Inf: reduce deltaT (a Courant"
            " number above 1 in the step before is the usual cause), enable"
            " implicit particle drag, or smooth the void fraction",
            t
        );
        return false;
    }

    //- Judge the fluid after its step
    void checkFluid
    (
        const volVectorField& U,
        const volScalarField& p,
        const scalar courant,
        const scalar t
    )
    {
        const scalar sumU = gSum(mag(U.primitiveField()));
        const scalar sumP = gSum(mag(p.primitiveField()));
        if (!std::isfinite(sumU) || !std::isfinite(sumP))
        {
            fail
            (
                "fluidNotFinite", 1, 0,
                "the fluid solution became NaN/Inf: reduce deltaT, enable implicit"
                " particle drag, or smooth the void fraction",
                t
            );
        }
        if (!std::isfinite(courant) || courant > maxCourant_)
        {
            fail
            (
                "courant", courant, maxCourant_,
                "the interstitial Courant number is too high: reduce deltaT"
                " (keep deltaT/demTimeStep a whole number)",
                t
            );
        }
    }

    //- Diagnosis for people and for stirtank (master only)
    void writeDiagnosis(const fileName& file, const scalar lastGoodTime) const
    {
        if (!Pstream::master() || !failed_)
        {
            return;
        }
        OFstream os(file);
        os  << "{\n"
            << "  \"criterion\": \"" << criterion_ << "\",\n"
            << "  \"value\": " << value_ << ",\n"
            << "  \"limit\": " << limit_ << ",\n"
            << "  \"time\": " << time_ << ",\n"
            << "  \"last_good_time\": " << lastGoodTime << ",\n"
            << "  \"advice\": \"" << advice_.c_str() << "\"\n"
            << "}\n";
        Info<< nl << "STABILITY CHECK FAILED at t = " << time_ << ": "
            << criterion_ << " = " << value_ << " (limit " << limit_ << ")" << nl
            << "    " << advice_.c_str() << nl
            << "    last good state written at t = " << lastGoodTime
            << "; diagnosis in " << file << endl;
    }
};

} // namespace Foam

#endif
